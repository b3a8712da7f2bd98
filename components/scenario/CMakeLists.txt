# Scenario files (format autotrans-scenario/1) and the exact solid geometry of a
# scenario: signed distance, segment clearance, raycasts, contacts. No DDS.
find_package(octomap REQUIRED)

add_library(autotrans_scenario STATIC
  src/scenario.cpp
  src/world.cpp
  src/geometry.cpp
  src/bvh.cpp
  src/voxel_grid.cpp)
target_include_directories(autotrans_scenario PUBLIC include PRIVATE src)
target_include_directories(autotrans_scenario SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(autotrans_scenario PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${OCTOMAP_LIBRARIES})
target_compile_options(autotrans_scenario PRIVATE ${AUTOTRANS_WARNINGS})

# Times a simulated depth frame and per-query costs (not a test).
add_executable(scenario_bench bench/scenario_bench.cpp)
target_link_libraries(scenario_bench PRIVATE autotrans_scenario)
target_compile_options(scenario_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(scenario_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

if(AUTOTRANS_BUILD_TESTS)
  add_executable(scenario_unit_tests
    tests/scenario_test.cpp
    tests/geometry_test.cpp
    tests/world_test.cpp
    tests/octomap_test.cpp)
  target_include_directories(scenario_unit_tests PRIVATE src)
  target_include_directories(scenario_unit_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(scenario_unit_tests PRIVATE autotrans_scenario ${OCTOMAP_LIBRARIES}
                        GTest::gtest_main)
  target_compile_options(scenario_unit_tests PRIVATE ${AUTOTRANS_WARNINGS})
  target_compile_definitions(scenario_unit_tests PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  gtest_discover_tests(scenario_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  set_property(GLOBAL APPEND PROPERTY AUTOTRANS_UNIT_TEST_TARGETS scenario_unit_tests)
endif()
