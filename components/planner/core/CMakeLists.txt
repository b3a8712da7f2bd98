# The planner facade: ESDF, kinodynamic A* seed, MINCO optimiser, independent check with
# retries, trajectory file result; parameters from config/planner.yaml. No DDS.
add_library(autotrans_planner_core STATIC src/planner.cpp src/planner_params.cpp src/passage_condition.cpp)
target_include_directories(autotrans_planner_core PUBLIC include)
target_link_libraries(autotrans_planner_core PUBLIC
  autotrans_trajectory_optimizer autotrans_planner_ipopt autotrans_frontend autotrans_esdf autotrans_trajectory
  autotrans_trajectory_check autotrans_scenario autotrans_vehicle autotrans_params)
target_compile_options(autotrans_planner_core PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(planner_core_unit_tests
  SOURCES tests/planner_test.cpp tests/planner_params_test.cpp tests/passage_condition_test.cpp
  LIBS autotrans_planner_core autotrans_scenario_families)

# The planner and the independent check agree with the passage condition on scenes it
# rejects (about 45 s of searching and optimising): its own binary, ctest label "slow"
# instead of "unit".
if(AUTOTRANS_BUILD_TESTS)
  add_executable(planner_passage_slow_tests tests/passage_planner_test.cpp)
  target_link_libraries(planner_passage_slow_tests PRIVATE autotrans_planner_core GTest::gtest_main)
  target_compile_options(planner_passage_slow_tests PRIVATE ${AUTOTRANS_WARNINGS})
  target_compile_definitions(planner_passage_slow_tests PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  gtest_discover_tests(planner_passage_slow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 300)
endif()

# Plan time and success rate on fixed-seed random-box scenes (not a test).
add_executable(planner_bench bench/planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE autotrans_planner_core)
target_compile_options(planner_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(planner_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

# Microseconds per evaluation of the optimiser's cost at the planner's seeds (not a test).
add_executable(cost_bench bench/cost_bench.cpp)
target_link_libraries(cost_bench PRIVATE autotrans_planner_core autotrans_scenario_families)
target_compile_options(cost_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(cost_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

# One optimisation at a generated scene's seed, cost terms per iteration (diagnostic, not a test).
add_executable(optimizer_trace bench/optimizer_trace.cpp)
target_link_libraries(optimizer_trace PRIVATE autotrans_planner_core autotrans_scenario_families)
target_compile_options(optimizer_trace PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(optimizer_trace PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
