# Kinodynamic hybrid A* front end on the payload with whole-body bubble checks
# (AutoTrans section IV-D). Eigen only.
add_library(autotrans_frontend STATIC
  src/double_integrator_obvp.cpp
  src/whole_body_bubbles.cpp
  src/kinodynamic_path.cpp
  src/kinodynamic_astar_params.cpp
  src/segment_feasibility.cpp
  src/geodesic_guide.cpp
  src/kinodynamic_astar.cpp)
target_include_directories(autotrans_frontend PUBLIC include)
target_link_libraries(autotrans_frontend PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_frontend PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(frontend_unit_tests
  SOURCES
    tests/double_integrator_obvp_test.cpp
    tests/whole_body_bubbles_test.cpp
    tests/kinodynamic_astar_test.cpp
    tests/kinodynamic_path_test.cpp
    tests/joint_swing_test.cpp
    tests/geodesic_guide_test.cpp
  LIBS autotrans_frontend)
# Own executable: it links the counting operator new (autotrans_heap_counter).
autotrans_unit_test(frontend_allocation_test
  SOURCES tests/allocation_test.cpp
  LIBS autotrans_frontend autotrans_heap_counter)

add_executable(frontend_bench bench/frontend_bench.cpp)
target_link_libraries(frontend_bench PRIVATE autotrans_frontend)
target_compile_options(frontend_bench PRIVATE ${AUTOTRANS_WARNINGS})

# The search alone on the generated planning families (ESDF as in the planner).
add_executable(family_search_bench bench/family_search_bench.cpp)
target_link_libraries(family_search_bench PRIVATE autotrans_frontend autotrans_esdf autotrans_scenario_families)
target_compile_options(family_search_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(family_search_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

# The search on a generated gap scenario (needs the families and the ESDF).
autotrans_unit_test(frontend_gap_family_test
  SOURCES tests/gap_family_test.cpp tests/geb079_search_test.cpp
  LIBS autotrans_frontend autotrans_esdf autotrans_scenario_families)
