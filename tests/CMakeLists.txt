# Conformance tests: real participant processes in an isolated network namespace
# (tests/isolated.sh), with their own /dev/shm. Skipped (77) without root.
add_executable(lockstep_fixture conformance/lockstep_fixture.cpp)
target_link_libraries(lockstep_fixture PRIVATE autotrans_runtime autotrans_vehicle)
target_compile_options(lockstep_fixture PRIVATE ${AUTOTRANS_WARNINGS})

add_executable(raw_publisher conformance/raw_publisher.cpp)
target_link_libraries(raw_publisher PRIVATE autotrans_runtime)
target_compile_options(raw_publisher PRIVATE ${AUTOTRANS_WARNINGS})

add_executable(large_samples conformance/large_samples.cpp)
target_link_libraries(large_samples PRIVATE autotrans_runtime)
target_compile_options(large_samples PRIVATE ${AUTOTRANS_WARNINGS})

foreach(name lockstep topic_tools validation launch launcher_signals launcher_valgrind shutdown doctor large sim_cli sim_bridge plan_cli planner_participant control_stack long_cable watchdog planner_hostile_map lockstep_member_loss planner_goal_memory qos_mismatch lockstep_bogus_ack lockstep_late_join lockstep_visibility lockstep_rejoin)
  add_test(NAME conformance_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isolated.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/conformance/${name}.sh $<TARGET_FILE_DIR:autotrans>)
  set_tests_properties(conformance_${name} PROPERTIES
    LABELS conformance SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE
    ENVIRONMENT "AUTOTRANS_CONFIG_DIR=${CMAKE_SOURCE_DIR}/config")
endforeach()

# One vehicle file reaches every part (unit label: no processes, no DDS).
autotrans_unit_test(vehicle_everywhere_tests SOURCES vehicle/vehicle_everywhere_test.cpp
                    LIBS autotrans_planner_core autotrans_trajectory_check autotrans_control_config autotrans_sim)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/interop/CMakeLists.txt)
  add_subdirectory(interop)
endif()
