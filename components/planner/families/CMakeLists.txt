# The planning benchmark's scenario families (squares, gap, clutter). No DDS.
add_library(autotrans_scenario_families STATIC src/scenario_families.cpp)
target_include_directories(autotrans_scenario_families PUBLIC include)
target_link_libraries(autotrans_scenario_families PUBLIC autotrans_scenario autotrans_vehicle)
target_compile_options(autotrans_scenario_families PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(scenario_families_unit_tests SOURCES tests/scenario_families_test.cpp
                    LIBS autotrans_scenario_families)
