# INDI angular-rate loop (AutoTrans section V.C): Butterworth filters, propeller
# model G1/G2, exact saturated rotor allocation, the INDI controller and the plain
# rate controller of the ablation. Eigen only.
add_library(autotrans_indi STATIC
  src/butterworth.cpp
  src/propeller_model.cpp
  src/rotor_allocation.cpp
  src/rate_controller.cpp
  src/indi_controller.cpp)
target_include_directories(autotrans_indi PUBLIC include)
target_link_libraries(autotrans_indi PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_indi PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(indi_unit_tests
  SOURCES tests/butterworth_test.cpp tests/propeller_model_test.cpp tests/rotor_allocation_test.cpp
          tests/params_test.cpp tests/closed_loop_test.cpp
  LIBS autotrans_indi autotrans_sim)

# Times one INDI update (not a test).
add_executable(indi_bench bench/indi_bench.cpp)
target_link_libraries(indi_bench PRIVATE autotrans_indi)
target_compile_options(indi_bench PRIVATE ${AUTOTRANS_WARNINGS})
