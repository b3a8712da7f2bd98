# The mapper (issue 17): depth points fused into an OctoMap (OctoMap's own update) and
# handed out as full and incremental MapUpdate blobs. No DDS inside.
find_package(octomap REQUIRED)

add_library(autotrans_mapper STATIC src/mapper.cpp src/checkpoint.cpp)
target_include_directories(autotrans_mapper PUBLIC include)
target_include_directories(autotrans_mapper SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(autotrans_mapper PUBLIC autotrans_params Eigen3::Eigen ${OCTOMAP_LIBRARIES})
target_compile_options(autotrans_mapper PRIVATE ${AUTOTRANS_WARNINGS})

# The planner's OctomapMap is the reader the blobs are tested against.
autotrans_unit_test(mapper_unit_tests
  SOURCES tests/mapper_test.cpp tests/graph2tree_test.cpp tests/checkpoint_test.cpp
  LIBS autotrans_mapper autotrans_planner_participant)

# Cost per fused cloud, bytes per second of the map topic, the planner's cost per update
# (not a test).
add_executable(mapper_bench bench/mapper_bench.cpp)
target_link_libraries(mapper_bench PRIVATE autotrans_mapper autotrans_planner_participant autotrans_sim
                      autotrans_scenario)
target_compile_options(mapper_bench PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(mapper_bench PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

# autotrans-mapper: the DDS participant (glue only).
add_subdirectory(participant)
