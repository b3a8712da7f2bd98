# autotrans-estimator: the external-force estimator as a DDS participant (glue only).
add_executable(autotrans-estimator main.cpp)
target_link_libraries(autotrans-estimator PRIVATE autotrans_estimator autotrans_control_config autotrans_runtime)
target_compile_options(autotrans-estimator PRIVATE ${AUTOTRANS_WARNINGS})
