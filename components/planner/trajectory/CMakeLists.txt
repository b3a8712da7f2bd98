# The payload trajectory (piecewise polynomials) and its file format
# autotrans-trajectory/1. No DDS.
find_package(nlohmann_json 3 REQUIRED)
add_library(autotrans_trajectory STATIC src/trajectory.cpp src/trajectory_io.cpp)
target_include_directories(autotrans_trajectory PUBLIC include)
target_link_libraries(autotrans_trajectory PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(autotrans_trajectory PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(trajectory_unit_tests SOURCES tests/trajectory_test.cpp LIBS autotrans_trajectory)
