# External-force estimator (AutoTrans section V.B): sliding window of residuals with
# Huber loss and a mean regulariser, solved by L-BFGS. Eigen only (plus the
# Butterworth filter and propeller model of indi/ and the L-BFGS of optim/).
add_library(autotrans_estimator STATIC
  src/force_window.cpp
  src/external_force_estimator.cpp)
target_include_directories(autotrans_estimator PUBLIC include)
target_link_libraries(autotrans_estimator PUBLIC autotrans_indi autotrans_optim Eigen3::Eigen)
target_compile_options(autotrans_estimator PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(estimator_unit_tests
  SOURCES tests/force_window_test.cpp tests/external_force_estimator_test.cpp tests/load_and_fly_test.cpp
  LIBS autotrans_estimator autotrans_state_estimator autotrans_sim autotrans_control_config)

# Times one estimator update (not a test).
add_executable(estimator_bench bench/estimator_bench.cpp)
target_link_libraries(estimator_bench PRIVATE autotrans_estimator)
target_compile_options(estimator_bench PRIVATE ${AUTOTRANS_WARNINGS})

# autotrans-estimator: the DDS participant (glue only).
add_subdirectory(participant)
