# Unconstrained smooth(-ish) minimisation: limited-memory BFGS with a Lewis-Overton
# weak-Wolfe line search. Eigen only; no DDS, no logging.
add_library(autotrans_optim STATIC src/lbfgs.cpp)
target_include_directories(autotrans_optim PUBLIC include)
target_link_libraries(autotrans_optim PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_optim PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(optim_unit_tests
  SOURCES tests/lbfgs_test.cpp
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
