# State estimator: motion capture + quadrotor IMU + cable IMU -> the full vehicle
# state (docs/state_estimator.md). Eigen only, no DDS.
add_library(autotrans_state_estimator STATIC
  src/cable_frame.cpp
  src/error_state.cpp
  src/state_estimator.cpp)
target_include_directories(autotrans_state_estimator PUBLIC include)
target_link_libraries(autotrans_state_estimator PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_state_estimator PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(state_estimator_unit_tests
  SOURCES tests/error_state_test.cpp tests/state_estimator_test.cpp tests/closed_loop_test.cpp
  LIBS autotrans_state_estimator autotrans_sim autotrans_indi autotrans_control_config autotrans_heap_counter)

# Times one IMU update and one (late) motion capture update (not a test).
add_executable(state_estimator_bench bench/state_estimator_bench.cpp)
target_link_libraries(state_estimator_bench PRIVATE autotrans_state_estimator)
target_compile_options(state_estimator_bench PRIVATE ${AUTOTRANS_WARNINGS})

# autotrans-state-estimator: the DDS participant (glue only).
add_subdirectory(participant)
