# Differential flatness of the quadrotor-cable-payload system (taut cable) and the
# planner's per-sample dynamic-feasibility penalties, with analytic gradients.
# Eigen only.
add_library(autotrans_flatness STATIC
  src/cable_kinematics.cpp
  src/flatness.cpp
  src/attitude.cpp
  src/penalties.cpp)
target_include_directories(autotrans_flatness PUBLIC include)
target_link_libraries(autotrans_flatness PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_flatness PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(flatness_unit_tests
  SOURCES
    tests/flatness_forward_test.cpp
    tests/flatness_gradient_test.cpp
    tests/penalties_test.cpp
  LIBS autotrans_flatness)
# Separate executable: it links the counting operator new (autotrans_heap_counter).
autotrans_unit_test(flatness_allocation_tests
  SOURCES tests/allocation_test.cpp
  LIBS autotrans_flatness autotrans_heap_counter)

add_executable(flatness_bench bench/flatness_bench.cpp)
target_link_libraries(flatness_bench PRIVATE autotrans_flatness)
target_compile_options(flatness_bench PRIVATE ${AUTOTRANS_WARNINGS})
