# The vehicle description (config/vehicle.yaml): masses, cable, inertia, radii, limits,
# rotors. Every component takes its vehicle from here. No DDS.
add_library(autotrans_vehicle STATIC src/vehicle.cpp)
target_include_directories(autotrans_vehicle PUBLIC include)
target_link_libraries(autotrans_vehicle PUBLIC autotrans_params Eigen3::Eigen)
target_compile_options(autotrans_vehicle PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(vehicle_unit_tests SOURCES tests/vehicle_test.cpp LIBS autotrans_vehicle)
