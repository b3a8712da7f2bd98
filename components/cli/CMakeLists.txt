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
  bench_envelope.cpp
  control_run.cpp
  bench_missions.cpp
  planner_io.cpp
  record.cpp
  replay.cpp
  options.cpp
  mission.cpp
  mission_file.cpp
  mission_observer.cpp
  report_command.cpp
  flight_report.cpp
  plot_series.cpp
  flight_video.cpp
  security_policy.cpp
  security_command.cpp)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
target_include_directories(autotrans SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(autotrans PRIVATE autotrans_runtime autotrans_sim autotrans_trajectory_check
                      autotrans_trajectory_plot autotrans_planner_core autotrans_scenario_families
                      autotrans_control_reference autotrans_control_config autotrans_trajectory_message
                      autotrans_vehicle autotrans_recording autotrans_contract_schemas opencv_core opencv_imgproc opencv_imgcodecs
                      opencv_videoio)
target_compile_options(autotrans PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(cli_unit_tests SOURCES launch_file_test.cpp launch_file.cpp mission_file_test.cpp mission_file.cpp
                    flight_video_test.cpp flight_video.cpp security_policy_test.cpp security_policy.cpp
                    LIBS autotrans_runtime autotrans_sim autotrans_scenario autotrans_vehicle autotrans_trajectory_plot
                    opencv_core opencv_imgproc opencv_videoio)
