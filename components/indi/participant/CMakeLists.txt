# autotrans-indi: the angular-rate loop (INDI or plain) as a DDS participant (glue only).
add_executable(autotrans-indi main.cpp)
target_link_libraries(autotrans-indi PRIVATE autotrans_indi autotrans_control_config autotrans_runtime)
target_compile_options(autotrans-indi PRIVATE ${AUTOTRANS_WARNINGS})
