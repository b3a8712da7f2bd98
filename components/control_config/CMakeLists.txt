# The control libraries' model parameters (NMPC, INDI, estimator) from the vehicle
# description. No DDS, no simulator.
add_library(autotrans_control_config STATIC src/vehicle_models.cpp)
target_include_directories(autotrans_control_config PUBLIC include)
target_link_libraries(autotrans_control_config PUBLIC autotrans_vehicle autotrans_nmpc autotrans_indi autotrans_estimator)
target_compile_options(autotrans_control_config PRIVATE ${AUTOTRANS_WARNINGS})
