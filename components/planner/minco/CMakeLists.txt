# MINCO (s = 4, degree 7, 3-D): minimum-snap spline from points and durations, its
# energy, adjoint gradient propagation, the virtual-time map. Eigen only.
add_library(autotrans_minco STATIC
  src/banded_lu.cpp
  src/minco.cpp
  src/virtual_time.cpp)
target_include_directories(autotrans_minco PUBLIC include)
target_link_libraries(autotrans_minco PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_minco PRIVATE ${AUTOTRANS_WARNINGS})

# Times set_parameters + gradient propagation for M = 5, 20, 100 (not a test).
add_executable(minco_bench bench/minco_bench.cpp)
target_link_libraries(minco_bench PRIVATE autotrans_minco)
target_compile_options(minco_bench PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(minco_unit_tests
  SOURCES tests/banded_lu_test.cpp tests/virtual_time_test.cpp tests/minco_test.cpp
          tests/minco_gradient_test.cpp
  LIBS autotrans_minco)

# The library sources again, with Eigen's allocation guard and assertions on.
autotrans_unit_test(minco_alloc_tests
  SOURCES tests/minco_alloc_test.cpp src/banded_lu.cpp src/minco.cpp
  LIBS Eigen3::Eigen)
if(TARGET minco_alloc_tests)
  target_include_directories(minco_alloc_tests PRIVATE include)
  target_compile_definitions(minco_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(minco_alloc_tests PRIVATE -UNDEBUG)
endif()
