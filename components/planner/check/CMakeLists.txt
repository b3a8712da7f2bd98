# The independent validity check of a trajectory against a scenario (exact
# geometry, finite differences; no code shared with the optimiser). No DDS.
add_library(autotrans_trajectory_check STATIC src/trajectory_check.cpp)
target_include_directories(autotrans_trajectory_check PUBLIC include)
target_link_libraries(autotrans_trajectory_check PUBLIC autotrans_trajectory autotrans_scenario autotrans_vehicle)
target_compile_options(autotrans_trajectory_check PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(trajectory_check_unit_tests SOURCES tests/trajectory_check_test.cpp
                    LIBS autotrans_trajectory_check)

add_executable(check_bench bench/check_bench.cpp)
target_link_libraries(check_bench PRIVATE autotrans_trajectory_check)
target_compile_options(check_bench PRIVATE ${AUTOTRANS_WARNINGS})
