# NMPC references from a payload trajectory (flatness map at the NMPC's stage
# times) and the figure-eight test trajectory of the AutoTrans control ablation.
# No DDS: Eigen, the flatness map, the trajectory class and the NMPC's types.
# Placed in the build by components/nmpc/participant (see there).
add_library(autotrans_control_reference STATIC
  src/reference_sampler.cpp
  src/trajectory_schedule.cpp
  src/yaw_limiter.cpp
  src/figure_eight.cpp)
target_include_directories(autotrans_control_reference PUBLIC include)
target_link_libraries(autotrans_control_reference PUBLIC autotrans_nmpc autotrans_flatness autotrans_trajectory Eigen3::Eigen)
target_compile_options(autotrans_control_reference PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(control_reference_unit_tests
  SOURCES tests/reference_sampler_test.cpp tests/figure_eight_test.cpp tests/trajectory_schedule_test.cpp
    tests/yaw_limiter_test.cpp
  LIBS autotrans_control_reference)
