# ThreadSanitizer (AUTOTRANS_TSAN; scripts/test-tsan, findings in README.md): the unit
# tests of the threaded parts and three lockstep conformance tests, every one labelled
# "tsan" (run them with ctest -L tsan: the tests labelled "unit" in this tree run
# without these options and the suppressions). Any report fails its test: halt_on_error ends the reporting process with
# TSan's exit code (66), and the conformance processes' reports, written to files, are
# checked by no_reports.sh at the end.
set(AUTOTRANS_TSAN_SUPPRESSIONS ${CMAKE_CURRENT_SOURCE_DIR}/suppressions.txt)
set(AUTOTRANS_TSAN_OPTIONS "halt_on_error=1 second_deadlock_stack=1 suppressions=${AUTOTRANS_TSAN_SUPPRESSIONS}")
set(AUTOTRANS_TSAN_REPORTS ${CMAKE_BINARY_DIR}/tsan-reports)

# Every program here that runs Fast DDS gets pthread_mutex_clocklock routed to a call
# TSan sees (clocklock.cpp says why); the executable's definition is the one Fast DDS
# binds to.
set(tsan_dds_targets runtime_unit_tests runtime_threads_tests lockstep_fixture)

# The runtime's threads together (receive threads, heartbeat and watchdog, lockstep
# master and member, signals), beside the runtime's own unit tests.
autotrans_unit_test(runtime_threads_tests SOURCES runtime_threads_test.cpp LIBS autotrans_runtime)

# The unit tests of the threaded parts: the runtime (Node with real DDS between
# participants of one process, lockstep bookkeeping, secure links), ParallelFor (the
# optimiser's thread team), and the test above.
set(tsan_unit_targets runtime_unit_tests optim_unit_tests runtime_threads_tests)
foreach(target ${tsan_dds_targets})
  target_sources(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/clocklock.cpp)
endforeach()
add_custom_target(tsan_test_binaries)
add_dependencies(tsan_test_binaries ${tsan_unit_targets} lockstep_fixture)
foreach(target ${tsan_unit_targets})
  # One process per executable (not per test as ctest -L unit runs them): TSan's start
  # and Fast DDS's are paid once, and tests that leave threads behind meet the next ones.
  add_test(NAME tsan_${target} COMMAND $<TARGET_FILE:${target}>)
  set_tests_properties(tsan_${target} PROPERTIES LABELS tsan TIMEOUT 600
                       ENVIRONMENT "TSAN_OPTIONS=${AUTOTRANS_TSAN_OPTIONS}")
endforeach()

# Three lockstep conformance tests (tests/conformance/): plant as master with filter and
# controller as members, each its own process built with TSan: the real receive threads
# against the main loops, two runs compared bit for bit and one in real time (lockstep),
# a member joining a running simulation (late_join), what a step may see (visibility).
# lockstep_fixture is all they start. The other lockstep tests are left out: under TSan
# member_loss kills its member before the master has seen it (its 1.5 s are timed for
# an optimised build) and rejoin takes 400 s (README.md). Need root (tests/isolated.sh);
# skipped (77) without.
add_test(NAME tsan_reports_clear COMMAND ${CMAKE_COMMAND} -E rm -rf ${AUTOTRANS_TSAN_REPORTS})
add_test(NAME tsan_reports_none COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_reports.sh ${AUTOTRANS_TSAN_REPORTS})
set_tests_properties(tsan_reports_clear PROPERTIES FIXTURES_SETUP tsan_reports LABELS tsan)
set_tests_properties(tsan_reports_none PROPERTIES FIXTURES_CLEANUP tsan_reports LABELS tsan)
foreach(name lockstep lockstep_late_join lockstep_visibility)
  add_test(NAME tsan_conformance_${name}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/isolated.sh ${CMAKE_SOURCE_DIR}/tests/conformance/${name}.sh
                   $<TARGET_FILE_DIR:lockstep_fixture>)
  set_tests_properties(tsan_conformance_${name} PROPERTIES
    LABELS tsan SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE FIXTURES_REQUIRED tsan_reports
    ENVIRONMENT "AUTOTRANS_CONFIG_DIR=${CMAKE_SOURCE_DIR}/config;TSAN_OPTIONS=${AUTOTRANS_TSAN_OPTIONS} log_path=${AUTOTRANS_TSAN_REPORTS}/report")
endforeach()
