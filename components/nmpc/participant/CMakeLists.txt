# autotrans-nmpc: the NMPC as a DDS participant (glue only).
add_executable(autotrans-nmpc main.cpp)
target_link_libraries(autotrans-nmpc PRIVATE autotrans_nmpc autotrans_control_reference autotrans_control_config
                      autotrans_trajectory_message autotrans_runtime)
target_compile_options(autotrans-nmpc PRIVATE ${AUTOTRANS_WARNINGS})
