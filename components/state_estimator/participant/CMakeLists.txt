# autotrans-state-estimator: the state estimator as a DDS participant (glue only).
add_executable(autotrans-state-estimator main.cpp)
target_link_libraries(autotrans-state-estimator PRIVATE autotrans_state_estimator autotrans_vehicle autotrans_runtime)
target_compile_options(autotrans-state-estimator PRIVATE ${AUTOTRANS_WARNINGS})
