# NMPC of AutoTrans (paper section V.A): prediction model with analytic sensitivities,
# a Riccati-based interior-point QP solver and the real-time-iteration controller.
# Depends on Eigen only.
add_library(autotrans_nmpc STATIC
  src/model.cpp
  src/riccati_qp.cpp
  src/nmpc.cpp)
target_include_directories(autotrans_nmpc PUBLIC include)
target_link_libraries(autotrans_nmpc PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_nmpc PRIVATE ${AUTOTRANS_WARNINGS})

# Times one RTI step in closed loop (not a test).
add_executable(nmpc_bench bench/nmpc_bench.cpp)
target_link_libraries(nmpc_bench PRIVATE autotrans_nmpc)
target_compile_options(nmpc_bench PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(nmpc_unit_tests
  SOURCES tests/model_test.cpp tests/riccati_qp_test.cpp tests/nmpc_test.cpp
  LIBS autotrans_nmpc autotrans_heap_counter)  # counting operator new (riccati_qp_test)
# Cross-check of the model against the simulator's physics (same system, independent code).
autotrans_unit_test(nmpc_sim_check_tests
  SOURCES tests/model_vs_sim_test.cpp
  LIBS autotrans_nmpc autotrans_sim)

# Offline check against Ipopt (Debian coinor-libipopt-dev): the same OCP solved to convergence.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)
autotrans_unit_test(nmpc_ipopt_tests
  SOURCES tests/nmpc_vs_ipopt_test.cpp
  LIBS autotrans_nmpc ${IPOPT_LINK_LIBRARIES})
if(TARGET nmpc_ipopt_tests)
  target_include_directories(nmpc_ipopt_tests SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
  target_compile_options(nmpc_ipopt_tests PRIVATE ${IPOPT_CFLAGS_OTHER})
endif()

# autotrans-nmpc: the DDS participant (glue only).
add_subdirectory(participant)
