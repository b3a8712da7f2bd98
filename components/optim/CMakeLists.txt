# Unconstrained smooth(-ish) minimisation: limited-memory BFGS with a Lewis-Overton
# weak-Wolfe line search, and a small thread team for loops inside one cost evaluation.
# Eigen and the standard library only; no DDS, no logging.
add_library(autotrans_optim STATIC src/lbfgs.cpp src/parallel_for.cpp)
find_package(Threads REQUIRED)
target_include_directories(autotrans_optim PUBLIC include)
target_link_libraries(autotrans_optim PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(autotrans_optim PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(optim_unit_tests
  SOURCES tests/lbfgs_test.cpp tests/parallel_for_test.cpp
  LIBS autotrans_optim)

# The same sources built with Eigen's allocation guard and assertions on: proves that
# minimize() allocates nothing once the solver is constructed.
autotrans_unit_test(optim_alloc_tests
  SOURCES tests/lbfgs_alloc_test.cpp src/lbfgs.cpp
  LIBS Eigen3::Eigen)
if(TARGET optim_alloc_tests)
  target_include_directories(optim_alloc_tests PRIVATE include)
  target_compile_definitions(optim_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(optim_alloc_tests PRIVATE -UNDEBUG)
endif()

# Benchmark (not a test). Compares against Debian's liblbfgs (package liblbfgs-dev) when
# it is installed; without it only this solver is timed.
add_executable(lbfgs_bench bench/lbfgs_bench.cpp)
target_link_libraries(lbfgs_bench PRIVATE autotrans_optim)
target_compile_options(lbfgs_bench PRIVATE ${AUTOTRANS_WARNINGS})
find_library(LIBLBFGS_LIBRARY lbfgs)
find_path(LIBLBFGS_INCLUDE_DIR lbfgs.h)
if(LIBLBFGS_LIBRARY AND LIBLBFGS_INCLUDE_DIR)
  target_include_directories(lbfgs_bench SYSTEM PRIVATE ${LIBLBFGS_INCLUDE_DIR})
  target_link_libraries(lbfgs_bench PRIVATE ${LIBLBFGS_LIBRARY})
  target_compile_definitions(lbfgs_bench PRIVATE AUTOTRANS_HAVE_LIBLBFGS)
endif()
