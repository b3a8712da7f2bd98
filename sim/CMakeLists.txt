# Physics of the quadrotor, cable and payload; no DDS inside.
add_library(autotrans_sim STATIC
  src/crash.cpp
  src/depth_camera.cpp
  src/disturbances.cpp
  src/physics.cpp
  src/rotor_model.cpp
  src/rotor_schedule.cpp
  src/truth_log.cpp
  src/sensors.cpp
  src/sim_config.cpp
  src/simulator.cpp)
target_include_directories(autotrans_sim PUBLIC include)
target_link_libraries(autotrans_sim PUBLIC autotrans_params autotrans_vehicle autotrans_scenario Eigen3::Eigen)
target_compile_options(autotrans_sim PRIVATE ${AUTOTRANS_WARNINGS})

if(AUTOTRANS_BUILD_TESTS)
  add_executable(sim_unit_tests tests/physics_test.cpp tests/rotor_model_test.cpp tests/sensors_test.cpp tests/depth_camera_test.cpp
                                tests/mocap_faults_test.cpp)
  target_link_libraries(sim_unit_tests PRIVATE autotrans_sim GTest::gtest_main)
  target_compile_options(sim_unit_tests PRIVATE ${AUTOTRANS_WARNINGS})
  target_compile_definitions(sim_unit_tests PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  gtest_discover_tests(sim_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  set_property(GLOBAL APPEND PROPERTY AUTOTRANS_UNIT_TEST_TARGETS sim_unit_tests)
endif()

# Benchmark, not a test (docs/benchmarks.md).
add_executable(sim_bench bench/sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE autotrans_sim)
target_compile_options(sim_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(sim_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
