// Real-time-iteration NMPC of AutoTrans (paper section V.A, eqs. (19)-(23)).
//
// Optimal control problem over N shooting intervals of `step` seconds (one RK4 step of
// PayloadModel each), for the state/input/frames of model.hpp:
//   min 1/2 sum_{k=0}^{N-1} ( |x_k (-) xr_k|^2_{Q_k} + |u_k - ur_k|^2_{H_k} ) + 1/2 |x_N (-) xr_N|^2_{Q_e}
//   s.t. x_0 = measured state, x_{k+1} = F(x_k, u_k; f_Q, f_L), u_min <= u_k <= u_max,
//   Q_k = exp(-b_x k/N) Q,  H_k = exp(-b_u k/N) H   (eq. (23)),
//   Q_e = terminal_factor * exp(-b_x) Q            (terminal weight; no terminal set).
// (The paper counts stages from 1; the state cost at k = 0 is a constant here because x_0 is fixed.)
// (-) is the error-state difference of model.hpp (attitude: 3-D rotation vector, quaternion
// sign-independent), so the QP lives in the 21-dimensional tangent space.
// Real-time iteration (one Gauss-Newton SQP step per sample):
//   prepare(): simulate every interval from the current iterate with RK4 sensitivities,
//     linearise dynamics and costs in error coordinates, build the QP (input bounds included).
//     Nothing in it depends on the measured state.
//   feedback(x): embed the measured state as the QP's fixed x_0 (its error against the
//     iterate's first node), solve the QP with the Riccati interior-point solver, update the
//     iterate and return u_0.
//   shift(elapsed): warm start for the next sample by moving the iterate `elapsed` seconds
//     along the horizon (exact shift by one interval when elapsed == step).
// External forces f_Q, f_L are online parameters, constant over the horizon.
#pragma once

#include <vector>

#include "autotrans/nmpc/model.hpp"
#include "autotrans/nmpc/riccati_qp.hpp"

namespace autotrans::nmpc {

// Defaults of the weights, error-state order [x_Q, x_L, v_Q, v_L, rho, rho_dot, theta].
ErrorState default_state_weight();
Input default_input_weight();  // [thrust (1/N^2), body rates (s^2/rad^2)]

struct NmpcParams {
  int horizon = 20;                                   // N, shooting intervals
  double step = 0.04;                                 // s, length of one interval
  ErrorState state_weight = default_state_weight();   // diag(Q), >= 0, units 1/(state unit)^2
  Input input_weight = default_input_weight();        // diag(H), > 0
  double state_decay = 1.0;                           // b_x, >= 0 (eq. (23))
  double input_decay = 1.0;                           // b_u, >= 0
  double terminal_factor = 10.0;                      // Q_e = terminal_factor exp(-b_x) Q, >= 0
  double thrust_min = 0.5;                            // N
  double thrust_max = 40.0;                           // N
  double rate_max = 6.0;                              // rad/s, |omega_i| <= rate_max per body axis
  ModelParams model;
  // Per-RTI QP: iteration cap, tolerance (residuals in N, rad/s and error-state units; 1e-6 is far
  // below what one RTI step resolves), initial complementarity.
  QpSettings qp = {30, 1e-6, 1.0};
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// Reference of one node (the caller fills it, e.g. from the flatness map).
struct ReferencePoint {
  State state = State::Zero();  // x_r (quaternion sign irrelevant)
  Input input = Input::Zero();  // u_r (unused at the last node)
};

class Nmpc {
 public:
  explicit Nmpc(const NmpcParams& params);  // validates; allocates everything

  const NmpcParams& params() const { return params_; }
  int horizon() const { return params_.horizon; }

  // Reference for nodes k = 0..N at times t + k step (size must be N+1; copied, no allocation).
  void set_reference(const std::vector<ReferencePoint>& reference);
  void set_external_forces(const ExternalForces& forces) { forces_ = forces; }
  // Resets the iterate to the reference (nodes and inputs, inputs clamped into the bounds)
  // with node 0 at `current`. Call after the first set_reference.
  void initialize(const State& current);

  void prepare();
  // Returns u_0 = [thrust (N), body rates (rad/s)]; within the bounds up to the QP tolerance.
  // If the QP fails (see last_qp_result()), the iterate is kept and its u_0 returned.
  Input feedback(const State& current);
  // Moves the iterate by elapsed seconds, 0 < elapsed <= step.
  void shift(double elapsed);

  // The current iterate: predicted nodes x_0..x_N and inputs u_0..u_{N-1}.
  const std::vector<State>& predicted_states() const { return states_; }
  const std::vector<Input>& predicted_inputs() const { return inputs_; }
  const QpResult& last_qp_result() const { return qp_result_; }
  // Max-norm of the last QP step (primal), a measure of RTI convergence.
  double last_step_norm() const { return last_step_norm_; }
  // Cost of the OCP at the current iterate (nodes as they are, defects ignored).
  double cost() const;

 private:
  double state_weight_scale(int k) const;  // exp(-b_x k/N), terminal factor at k = N
  double input_weight_scale(int k) const;  // exp(-b_u k/N)
  void linearize_cost(int k, QpStateMatrix& hessian, QpStateVector& gradient) const;

  NmpcParams params_;
  PayloadModel model_;
  ExternalForces forces_;
  std::vector<ReferencePoint> reference_;
  std::vector<State> states_;
  std::vector<Input> inputs_;
  Input input_lower_, input_upper_;
  QpProblem qp_;
  QpSolution qp_solution_;
  RiccatiQpSolver qp_solver_;
  QpResult qp_result_;
  double last_step_norm_ = 0;
  bool has_reference_ = false;
};

}  // namespace autotrans::nmpc
