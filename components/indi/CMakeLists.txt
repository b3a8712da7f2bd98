# INDI angular-rate loop (AutoTrans section V.C): Butterworth filters, propeller
# model G1/G2, exact saturated rotor allocation, the INDI controller and the plain
# rate PID of the ablation (the baseline without INDI). Eigen only.
add_library(autotrans_indi STATIC
  src/butterworth.cpp
  src/propeller_model.cpp
  src/rotor_allocation.cpp
  src/rate_loop.cpp
  src/rate_pid.cpp
  src/indi_controller.cpp
  src/motor_time_constant_estimator.cpp
  src/level_hold.cpp
  src/input_selection.cpp)
target_include_directories(autotrans_indi PUBLIC include)
target_link_libraries(autotrans_indi PUBLIC Eigen3::Eigen)
target_compile_options(autotrans_indi PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(indi_unit_tests
  SOURCES tests/butterworth_test.cpp tests/propeller_model_test.cpp tests/rotor_allocation_test.cpp
          tests/params_test.cpp tests/closed_loop_test.cpp tests/rate_pid_test.cpp
          tests/motor_mismatch_test.cpp tests/motor_time_constant_estimator_test.cpp
          tests/level_hold_test.cpp tests/input_selection_test.cpp
  LIBS autotrans_indi autotrans_sim autotrans_control_config)

# Times one INDI update (not a test).
add_executable(indi_bench bench/indi_bench.cpp)
target_link_libraries(indi_bench PRIVATE autotrans_indi)
target_compile_options(indi_bench PRIVATE ${AUTOTRANS_WARNINGS})

# The per-sample updates of INDI and the estimator allocate nothing: their sources
# (and the L-BFGS they call) built again with Eigen's allocation guard and
# assertions on. Defined here because indi/ is configured after estimator/ and optim/.
if(AUTOTRANS_BUILD_TESTS AND TARGET autotrans_estimator AND TARGET autotrans_optim)
  set(guarded_sources "")
  foreach(library autotrans_indi autotrans_estimator autotrans_optim)
    get_target_property(library_dir ${library} SOURCE_DIR)
    get_target_property(library_sources ${library} SOURCES)
    foreach(source ${library_sources})
      list(APPEND guarded_sources ${library_dir}/${source})
    endforeach()
  endforeach()
  autotrans_unit_test(control_alloc_tests SOURCES tests/alloc_test.cpp ${guarded_sources} LIBS Eigen3::Eigen)
  target_include_directories(control_alloc_tests PRIVATE
    $<TARGET_PROPERTY:autotrans_indi,INTERFACE_INCLUDE_DIRECTORIES>
    $<TARGET_PROPERTY:autotrans_estimator,INTERFACE_INCLUDE_DIRECTORIES>
    $<TARGET_PROPERTY:autotrans_optim,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(control_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(control_alloc_tests PRIVATE -UNDEBUG)
endif()

# autotrans-indi: the DDS participant (glue only).
add_subdirectory(participant)
