# The planner facade: ESDF, kinodynamic A* seed, MINCO optimiser, independent check with
# retries, trajectory file result; parameters from config/planner.yaml. No DDS.
add_library(autotrans_planner_core STATIC src/planner.cpp src/planner_params.cpp)
target_include_directories(autotrans_planner_core PUBLIC include)
target_link_libraries(autotrans_planner_core PUBLIC
  autotrans_trajectory_optimizer autotrans_planner_ipopt autotrans_frontend autotrans_esdf autotrans_trajectory
  autotrans_trajectory_check autotrans_scenario autotrans_vehicle autotrans_params)
target_compile_options(autotrans_planner_core PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(planner_core_unit_tests
  SOURCES tests/planner_test.cpp tests/planner_params_test.cpp
  LIBS autotrans_planner_core autotrans_scenario_families)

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
