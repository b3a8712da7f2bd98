# libFuzzer targets (tests/fuzz/README.md), built only with -DAUTOTRANS_FUZZ=ON and clang
# (scripts/test-fuzz). The libraries they link are instrumented by the top-level option
# (-fsanitize=fuzzer-no-link,address,undefined); each target adds libFuzzer's main.
# `fuzz_targets` builds exactly these and what they link: a handful of the project's
# libraries, and single sources of the larger ones (the simulator's schema, the planner's
# map, the runtime's validation) rather than the libraries whole.
find_package(octomap REQUIRED)

add_custom_target(fuzz_targets)
set(AUTOTRANS_CLI_DIR ${PROJECT_SOURCE_DIR}/components/cli)

# The subscribers' validation (components/runtime/src/validation.cpp) without the rest of
# the runtime (its DDS node).
add_library(autotrans_fuzz_validation STATIC ${PROJECT_SOURCE_DIR}/components/runtime/src/validation.cpp)
target_include_directories(autotrans_fuzz_validation PUBLIC ${PROJECT_SOURCE_DIR}/components/runtime/include)
target_link_libraries(autotrans_fuzz_validation PUBLIC autotrans_msgs autotrans_params yaml-cpp)

# autotrans_fuzz_target(<name> [SOURCES extra.cpp ...] [LIBS lib ...]): fuzz_<name> from
# fuzz_<name>.cpp.
function(autotrans_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${AUTOTRANS_CLI_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${AUTOTRANS_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  add_dependencies(fuzz_targets fuzz_${name})
endfunction()

autotrans_fuzz_target(scenario LIBS autotrans_scenario)
autotrans_fuzz_target(params SOURCES ${PROJECT_SOURCE_DIR}/sim/src/sim_config.cpp ${PROJECT_SOURCE_DIR}/sim/src/depth_camera.cpp
                      LIBS autotrans_vehicle autotrans_scenario)
target_include_directories(fuzz_params PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)
autotrans_fuzz_target(launch SOURCES ${AUTOTRANS_CLI_DIR}/launch_file.cpp LIBS autotrans_params)
autotrans_fuzz_target(mission SOURCES ${AUTOTRANS_CLI_DIR}/mission_file.cpp ${PROJECT_SOURCE_DIR}/sim/src/sim_config.cpp
                      ${PROJECT_SOURCE_DIR}/sim/src/depth_camera.cpp
                      LIBS autotrans_scenario autotrans_vehicle)
target_include_directories(fuzz_mission PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)
autotrans_fuzz_target(map_update
  SOURCES ${PROJECT_SOURCE_DIR}/components/planner/participant/src/octomap_map.cpp
          ${PROJECT_SOURCE_DIR}/components/planner/esdf/src/occupancy_grid.cpp
  LIBS autotrans_fuzz_validation autotrans_scenario ${OCTOMAP_LIBRARIES})
target_include_directories(fuzz_map_update PRIVATE ${PROJECT_SOURCE_DIR}/components/planner/participant/include
                           ${PROJECT_SOURCE_DIR}/components/planner/esdf/include)
target_include_directories(fuzz_map_update SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
autotrans_fuzz_target(goal LIBS autotrans_fuzz_validation)
autotrans_fuzz_target(trajectory LIBS autotrans_fuzz_validation autotrans_trajectory_message)
autotrans_fuzz_target(samples LIBS autotrans_fuzz_validation)
autotrans_fuzz_target(trajectory_json LIBS autotrans_trajectory_message)
autotrans_fuzz_target(message_yaml LIBS autotrans_fuzz_validation)

# The generated seeds (not a fuzz target; run by hand when the contract changes).
add_executable(fuzz_make_corpus make_corpus.cpp ${PROJECT_SOURCE_DIR}/components/planner/participant/src/octomap_map.cpp
               ${PROJECT_SOURCE_DIR}/components/planner/esdf/src/occupancy_grid.cpp)
target_include_directories(fuzz_make_corpus PRIVATE ${PROJECT_SOURCE_DIR}/components/planner/participant/include
                           ${PROJECT_SOURCE_DIR}/components/planner/esdf/include)
target_include_directories(fuzz_make_corpus SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(fuzz_make_corpus PRIVATE autotrans_fuzz_validation autotrans_trajectory_message autotrans_scenario
                      ${OCTOMAP_LIBRARIES})
target_compile_options(fuzz_make_corpus PRIVATE ${AUTOTRANS_WARNINGS})
add_dependencies(fuzz_targets fuzz_make_corpus)
