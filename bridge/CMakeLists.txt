# autotrans-sim-bridge: the simulator as a participant (clock master).
add_executable(autotrans-sim-bridge sim/main.cpp)
target_link_libraries(autotrans-sim-bridge PRIVATE autotrans_runtime autotrans_sim)
target_compile_options(autotrans-sim-bridge PRIVATE ${AUTOTRANS_WARNINGS})
