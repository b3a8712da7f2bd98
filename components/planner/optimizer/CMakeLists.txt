# The MINCO spatio-temporal trajectory optimiser of the AutoTrans planner (paper
# section IV): snap energy + time + quadrature of whole-body collision and feasibility
# penalties, exact gradient, L-BFGS. Eigen only (no DDS, no logging).
add_library(autotrans_trajectory_optimizer STATIC
  src/trajectory_cost.cpp
  src/trajectory_optimizer.cpp)
target_include_directories(autotrans_trajectory_optimizer PUBLIC include)
target_link_libraries(autotrans_trajectory_optimizer PUBLIC
  autotrans_flatness autotrans_minco autotrans_optim autotrans_trajectory autotrans_frontend)
target_compile_options(autotrans_trajectory_optimizer PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(trajectory_optimizer_unit_tests
  SOURCES tests/trajectory_cost_gradient_test.cpp tests/trajectory_optimizer_test.cpp
  LIBS autotrans_trajectory_optimizer autotrans_esdf autotrans_frontend autotrans_trajectory_check)

# The cost, MINCO and flatness sources again, built with Eigen's allocation guard and
# assertions on: proves that the cost function allocates nothing.
set(_planner ${CMAKE_CURRENT_SOURCE_DIR}/..)
autotrans_unit_test(trajectory_optimizer_alloc_tests
  SOURCES tests/allocation_test.cpp src/trajectory_cost.cpp src/trajectory_optimizer.cpp
          ${_planner}/minco/src/banded_lu.cpp ${_planner}/minco/src/minco.cpp
          ${_planner}/minco/src/virtual_time.cpp
          ${_planner}/flatness/src/cable_kinematics.cpp ${_planner}/flatness/src/flatness.cpp
          ${_planner}/flatness/src/attitude.cpp ${_planner}/flatness/src/penalties.cpp
          ${_planner}/frontend/src/whole_body_bubbles.cpp ${_planner}/trajectory/src/trajectory.cpp
          ${CMAKE_SOURCE_DIR}/components/optim/src/lbfgs.cpp
          ${CMAKE_SOURCE_DIR}/components/optim/src/parallel_for.cpp
  LIBS Eigen3::Eigen Threads::Threads)
if(TARGET trajectory_optimizer_alloc_tests)
  target_include_directories(trajectory_optimizer_alloc_tests PRIVATE include
    ${_planner}/minco/include ${_planner}/flatness/include ${_planner}/frontend/include
    ${_planner}/trajectory/include
    ${_planner}/flatness/src ${CMAKE_SOURCE_DIR}/components/optim/include)
  target_compile_definitions(trajectory_optimizer_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(trajectory_optimizer_alloc_tests PRIVATE -UNDEBUG)
endif()
