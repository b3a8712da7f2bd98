# The participant runtime: typed DDS publish/subscribe with QoS profiles,
# validation, parameters, clock, lockstep, heartbeat, shutdown.
# Parameter files alone (no DDS): for libraries such as sim/ and the planner.
add_library(autotrans_params STATIC src/params.cpp src/participant_args.cpp src/shutdown.cpp)
target_include_directories(autotrans_params PUBLIC include)
target_link_libraries(autotrans_params PUBLIC yaml-cpp)
target_compile_options(autotrans_params PRIVATE ${AUTOTRANS_WARNINGS})

add_library(autotrans_runtime STATIC
  src/contract.cpp
  src/lockstep.cpp
  src/node.cpp
  src/qos.cpp
  src/secure_links.cpp
  src/security_check.cpp
  src/validation.cpp)
target_include_directories(autotrans_runtime PUBLIC include)
find_package(OpenSSL REQUIRED)
target_link_libraries(autotrans_runtime PUBLIC autotrans_params autotrans_msgs fastrtps spdlog::spdlog yaml-cpp
                      PRIVATE OpenSSL::Crypto)
target_compile_options(autotrans_runtime PRIVATE ${AUTOTRANS_WARNINGS})
target_compile_definitions(autotrans_runtime PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")

if(AUTOTRANS_BUILD_TESTS)
  add_executable(runtime_unit_tests
    tests/params_test.cpp
    tests/message_yaml_test.cpp
    tests/validation_test.cpp
    tests/contract_test.cpp
    tests/qos_test.cpp
    tests/lockstep_bookkeeping_test.cpp
    tests/security_options_test.cpp
    tests/secure_links_test.cpp)
  target_link_libraries(runtime_unit_tests PRIVATE autotrans_runtime GTest::gtest_main)
  target_compile_options(runtime_unit_tests PRIVATE ${AUTOTRANS_WARNINGS})
  target_compile_definitions(runtime_unit_tests PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  gtest_discover_tests(runtime_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  set_property(GLOBAL APPEND PROPERTY AUTOTRANS_UNIT_TEST_TARGETS runtime_unit_tests)
endif()
