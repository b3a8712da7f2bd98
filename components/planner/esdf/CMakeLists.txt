# Signed Euclidean distance field (ESDF) for the planner: solids of a scenario::World
# (or a plain occupancy grid) rasterised at voxel centres, exact squared Euclidean
# distance transform (Felzenszwalb & Huttenlocher), trilinear queries with gradient.
# OctoMap is used privately to read the leaves of a scenario's octomap obstacles.
find_package(octomap REQUIRED)

add_library(autotrans_esdf STATIC
  src/distance_transform.cpp
  src/occupancy_grid.cpp
  src/world_occupancy.cpp
  src/esdf.cpp)
target_include_directories(autotrans_esdf PUBLIC include PRIVATE src)
target_include_directories(autotrans_esdf SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(autotrans_esdf PUBLIC Eigen3::Eigen autotrans_scenario PRIVATE ${OCTOMAP_LIBRARIES})
target_compile_options(autotrans_esdf PRIVATE ${AUTOTRANS_WARNINGS})

# Build time of a local region and query cost (not a test).
add_executable(esdf_bench bench/esdf_bench.cpp)
target_link_libraries(esdf_bench PRIVATE autotrans_esdf)
target_compile_options(esdf_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(esdf_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

autotrans_unit_test(esdf_unit_tests
  SOURCES
    tests/distance_transform_test.cpp
    tests/esdf_world_test.cpp
    tests/esdf_query_test.cpp
    tests/esdf_octomap_test.cpp
    tests/esdf_rebuild_test.cpp
  LIBS autotrans_esdf ${OCTOMAP_LIBRARIES})
if(TARGET esdf_unit_tests)
  target_include_directories(esdf_unit_tests PRIVATE src)
  target_include_directories(esdf_unit_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()

# Own executable: it links the counting operator new (autotrans_heap_counter).
autotrans_unit_test(esdf_allocation_test
  SOURCES tests/esdf_allocation_test.cpp
  LIBS autotrans_esdf autotrans_heap_counter)
