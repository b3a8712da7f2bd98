# Offline Ipopt backend of the planner: the MINCO trajectory problem of the real-time
# planner (snap energy + time, same limits and whole-body bubbles) with explicit
# inequality constraints at sample points, solved by Ipopt (Debian coinor-libipopt-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(autotrans_planner_ipopt STATIC
  src/smooth_distance.cpp
  src/minco_nlp.cpp
  src/ipopt_tnlp.cpp
  src/ipopt_backend.cpp)
target_include_directories(autotrans_planner_ipopt PUBLIC include PRIVATE src)
target_link_libraries(autotrans_planner_ipopt
  PUBLIC autotrans_minco autotrans_flatness autotrans_esdf
  PRIVATE PkgConfig::IPOPT)
target_compile_options(autotrans_planner_ipopt PRIVATE ${AUTOTRANS_WARNINGS})

# Times a typical solve (M = 5, 16 samples per piece, one box obstacle); not a test.
add_executable(ipopt_bench bench/ipopt_bench.cpp)
target_link_libraries(ipopt_bench PRIVATE autotrans_planner_ipopt)
target_include_directories(ipopt_bench PRIVATE tests)
target_compile_options(ipopt_bench PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(planner_ipopt_unit_tests
  SOURCES tests/ipopt_derivative_test.cpp tests/ipopt_solve_test.cpp
          tests/ipopt_validation_test.cpp
  LIBS autotrans_planner_ipopt autotrans_optim PkgConfig::IPOPT)
if(TARGET planner_ipopt_unit_tests)
  target_include_directories(planner_ipopt_unit_tests PRIVATE src)
endif()
