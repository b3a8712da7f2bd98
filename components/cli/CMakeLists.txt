# The `autotrans` command-line tool.
add_executable(autotrans
  main.cpp
  topic.cpp
  launch.cpp
  launch_file.cpp
  doctor.cpp
  discovery.cpp
  bench_dds.cpp
  sim_command.cpp
  check_command.cpp
  plan_command.cpp
  bench_planning.cpp
  bench_control.cpp
  planner_io.cpp
  options.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
target_include_directories(autotrans SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(autotrans PRIVATE autotrans_runtime autotrans_sim autotrans_trajectory_check
                      autotrans_trajectory_plot autotrans_planner_core autotrans_scenario_families
                      autotrans_control_reference autotrans_control_config autotrans_trajectory_message
                      autotrans_vehicle opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_options(autotrans PRIVATE ${AUTOTRANS_WARNINGS})

if(AUTOTRANS_BUILD_TESTS)
  add_executable(cli_unit_tests launch_file_test.cpp launch_file.cpp)
  target_link_libraries(cli_unit_tests PRIVATE autotrans_runtime GTest::gtest_main)
  target_compile_options(cli_unit_tests PRIVATE ${AUTOTRANS_WARNINGS})
  gtest_discover_tests(cli_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
