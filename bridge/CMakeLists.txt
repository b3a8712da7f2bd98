# The bridge's own failsafe, as a flight controller's (no DDS inside).
add_library(autotrans_bridge_failsafe STATIC failsafe/src/failsafe.cpp)
target_include_directories(autotrans_bridge_failsafe PUBLIC failsafe/include)
target_link_libraries(autotrans_bridge_failsafe PUBLIC autotrans_indi)
target_compile_options(autotrans_bridge_failsafe PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(bridge_failsafe_unit_tests
  SOURCES failsafe/tests/failsafe_test.cpp
  LIBS autotrans_bridge_failsafe autotrans_sim autotrans_control_config)

# autotrans-sim-bridge: the simulator as a participant (clock master).
add_executable(autotrans-sim-bridge sim/main.cpp)
target_link_libraries(autotrans-sim-bridge PRIVATE autotrans_runtime autotrans_sim autotrans_bridge_failsafe
                      autotrans_control_config)
target_compile_options(autotrans-sim-bridge PRIVATE ${AUTOTRANS_WARNINGS})
