set(AUTOTRANS_ASAN_REPORTS ${CMAKE_BINARY_DIR}/asan-reports)
# Every process of every test writes what AddressSanitizer finds (memory errors and, at
# exit, leaks) to a file of its own; the suite fails if any was written.
# new_delete_type_mismatch=0: Fast DDS 2.9 itself deletes its StatisticsReaderImpl
# through a base of another size (~RTPSReader, in every participant's destructor); ASan's
# suppression files cannot name this check, so it is off for all code.
set(AUTOTRANS_ASAN_ENVIRONMENT
    "ASAN_OPTIONS=log_path=${AUTOTRANS_ASAN_REPORTS}/report:detect_leaks=1:new_delete_type_mismatch=0:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/asan/suppressions.txt"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/asan/leak_suppressions.txt"
    "UBSAN_OPTIONS=log_path=${AUTOTRANS_ASAN_REPORTS}/report:print_stacktrace=1:halt_on_error=1")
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

add_executable(launch_peer conformance/launch_peer.cpp)
target_link_libraries(launch_peer PRIVATE autotrans_runtime)
target_compile_options(launch_peer PRIVATE ${AUTOTRANS_WARNINGS})

# record_replay reads its recordings back with @mcap/core from npm, installed by
# with_mcap_core.sh before the namespace is entered (the namespace has no network).
set(conformance_wrapper_record_replay ${CMAKE_CURRENT_SOURCE_DIR}/with_mcap_core.sh)
foreach(name record_replay lockstep topic_tools validation launch launcher_signals launcher_valgrind shutdown doctor large sim_cli sim_bridge plan_cli planner_participant control_stack long_cable watchdog planner_hostile_map lockstep_member_loss planner_goal_memory qos_mismatch lockstep_bogus_ack lockstep_late_join lockstep_visibility lockstep_rejoin mapper mission mission_unknown launch_together stale_forces control_failsafes planner_gone message_loss respawn mapper_respawn cpu_starvation
             state_estimator_streams security indi_streams tracking_handshake)
  add_test(NAME conformance_${name}
           COMMAND ${conformance_wrapper_${name}} ${CMAKE_CURRENT_SOURCE_DIR}/isolated.sh
                   ${CMAKE_CURRENT_SOURCE_DIR}/conformance/${name}.sh $<TARGET_FILE_DIR:autotrans>)
  set_tests_properties(conformance_${name} PROPERTIES
    LABELS conformance SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE
    ENVIRONMENT "AUTOTRANS_CONFIG_DIR=${CMAKE_SOURCE_DIR}/config")
  if(AUTOTRANS_ASAN)
    set_tests_properties(conformance_${name} PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED asan_reports
                         ENVIRONMENT "AUTOTRANS_CONFIG_DIR=${CMAKE_SOURCE_DIR}/config;${AUTOTRANS_ASAN_ENVIRONMENT}")
  endif()
endforeach()
if(AUTOTRANS_ASAN)
  add_test(NAME asan_reports_clear COMMAND ${CMAKE_COMMAND} -E rm -rf ${AUTOTRANS_ASAN_REPORTS})
  add_test(NAME asan_reports_none COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/asan/no_reports.sh ${AUTOTRANS_ASAN_REPORTS})
  set_tests_properties(asan_reports_clear PROPERTIES FIXTURES_SETUP asan_reports LABELS conformance)
  set_tests_properties(asan_reports_none PROPERTIES FIXTURES_CLEANUP asan_reports LABELS conformance)
endif()

# One vehicle file reaches every part (unit label: no processes, no DDS).
autotrans_unit_test(vehicle_everywhere_tests SOURCES vehicle/vehicle_everywhere_test.cpp
                    LIBS autotrans_planner_core autotrans_trajectory_check autotrans_control_config autotrans_sim)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/interop/CMakeLists.txt)
  add_subdirectory(interop)
endif()

# Everything the conformance scripts start (scripts/test-asan builds only these).
add_custom_target(conformance_binaries)
add_dependencies(conformance_binaries autotrans autotrans-estimator autotrans-indi autotrans-mapper autotrans-nmpc
                 autotrans-state-estimator
                 autotrans-planner mapper_map_reader
                 autotrans-sim-bridge large_samples launch_peer lockstep_fixture planner_map_publisher planner_nan_goal raw_publisher)
if(TARGET interop_fastdds_side)
  add_dependencies(conformance_binaries interop_fastdds_side interop_cyclone_peer)
endif()
# Every executable behind a test labelled "unit" (scripts/test-asan builds these too).
get_property(autotrans_unit_test_targets GLOBAL PROPERTY AUTOTRANS_UNIT_TEST_TARGETS)
add_custom_target(unit_test_binaries)
if(autotrans_unit_test_targets)
  add_dependencies(unit_test_binaries ${autotrans_unit_test_targets})
endif()
