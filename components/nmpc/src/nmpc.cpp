#include "autotrans/nmpc/nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::nmpc {
namespace {

using index::kAttitude;
using Vector4 = Eigen::Vector4d;

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("NmpcParams.") + field + " " + what);
}

// Jacobian of a (+) delta (-) b with respect to delta at delta = 0 for the attitude block
// (identity for every other block): d theta / d q_a * d q_a / d delta.
Eigen::Matrix3d attitude_error_jacobian(const State& a, const State& b) {
  return attitude_difference_jacobian(a.segment<4>(kAttitude), b.segment<4>(kAttitude)) *
         attitude_retract_jacobian(a.segment<4>(kAttitude));
}

// x (+) alpha (y (-) x): moves x towards y along the error-state geodesic.
State interpolate(const State& x, const State& y, double alpha) {
  return state_retract(x, alpha * state_difference(y, x));
}

}  // namespace

ErrorState default_state_weight() {
  ErrorState w;
  w << Eigen::Vector3d::Constant(50), Eigen::Vector3d::Constant(200),  // x_Q, x_L (1/m^2)
      Eigen::Vector3d::Constant(5), Eigen::Vector3d::Constant(10),     // v_Q, v_L (s^2/m^2)
      Eigen::Vector3d::Constant(20), Eigen::Vector3d::Constant(2),     // rho (1), rho_dot (s^2)
      Eigen::Vector3d::Constant(5);                                     // attitude (1/rad^2)
  return w;
}

Input default_input_weight() { return Input(0.05, 0.5, 0.5, 0.5); }

void NmpcParams::validate() const {
  require(horizon >= 1, "horizon", "must be at least 1");
  require(step > 0 && std::isfinite(step), "step", "must be positive");
  require(state_weight.allFinite() && state_weight.minCoeff() >= 0, "state_weight", "must be finite and >= 0");
  require(input_weight.allFinite() && input_weight.minCoeff() > 0, "input_weight", "must be finite and > 0");
  require(state_decay >= 0 && std::isfinite(state_decay), "state_decay", "must be >= 0");
  require(input_decay >= 0 && std::isfinite(input_decay), "input_decay", "must be >= 0");
  require(terminal_factor >= 0 && std::isfinite(terminal_factor), "terminal_factor", "must be >= 0");
  require(thrust_min >= 0 && std::isfinite(thrust_min), "thrust_min", "must be >= 0");
  require(thrust_max > thrust_min && std::isfinite(thrust_max), "thrust_max", "must exceed thrust_min");
  require(rate_max > 0 && std::isfinite(rate_max), "rate_max", "must be positive");
  model.validate();
  qp.validate();
}

Nmpc::Nmpc(const NmpcParams& params)
    : params_((params.validate(), params)),
      model_(params.model),
      reference_(static_cast<size_t>(params.horizon + 1)),
      states_(static_cast<size_t>(params.horizon + 1), State::Zero()),
      inputs_(static_cast<size_t>(params.horizon), Input::Zero()),
      qp_(params.horizon),
      qp_solution_(params.horizon),
      qp_solver_(params.horizon, params.qp) {
  input_lower_ << params.thrust_min, -Eigen::Vector3d::Constant(params.rate_max);
  input_upper_ << params.thrust_max, Eigen::Vector3d::Constant(params.rate_max);
}

void Nmpc::set_reference(const std::vector<ReferencePoint>& reference) {
  if (reference.size() != reference_.size())
    throw std::invalid_argument("Nmpc::set_reference: need horizon + 1 reference points");
  std::copy(reference.begin(), reference.end(), reference_.begin());
  has_reference_ = true;
}

void Nmpc::initialize(const State& current) {
  if (!has_reference_) throw std::logic_error("Nmpc::initialize: set_reference first");
  for (int k = 0; k <= horizon(); ++k) states_[k] = reference_[k].state;
  for (int k = 0; k < horizon(); ++k)
    inputs_[k] = reference_[k].input.cwiseMax(input_lower_).cwiseMin(input_upper_);
  states_[0] = current;
}

double Nmpc::state_weight_scale(int k) const {
  const double decay = std::exp(-params_.state_decay * k / horizon());
  return k == horizon() ? params_.terminal_factor * decay : decay;
}

double Nmpc::input_weight_scale(int k) const { return std::exp(-params_.input_decay * k / horizon()); }

void Nmpc::linearize_cost(int k, QpStateMatrix& hessian, QpStateVector& gradient) const {
  // Gauss-Newton on r(delta) = (x_k (+) delta) (-) xr_k: J = I except the attitude block.
  const ErrorState residual = state_difference(states_[k], reference_[k].state);
  const ErrorState weight = state_weight_scale(k) * params_.state_weight;
  const Eigen::Matrix3d j = attitude_error_jacobian(states_[k], reference_[k].state);
  hessian.setZero();
  hessian.diagonal().head<kAttitude>() = weight.head<kAttitude>();
  const Eigen::Matrix3d attitude_weight = weight.tail<3>().asDiagonal();
  hessian.block<3, 3>(kAttitude, kAttitude) = j.transpose() * attitude_weight * j;
  gradient.head<kAttitude>() = weight.head<kAttitude>().cwiseProduct(residual.head<kAttitude>());
  gradient.tail<3>() = j.transpose() * attitude_weight * residual.tail<3>();
}

void Nmpc::prepare() {
  const int n = horizon();
  StateJacobian a;
  InputJacobian b;
  State next;
  for (int k = 0; k < n; ++k) {
    QpStage& st = qp_.stages[k];
    model_.rk4_step_with_sensitivities(states_[k], inputs_[k], forces_, params_.step, &next, &a, &b);
    // Error coordinates: dx_{k+1} = G (Phi_x E dx_k + Phi_u du_k) + (next (-) x_{k+1}), with
    // E = d(x_k (+) dx)/d dx (identity but the 4x3 attitude block) and G = d(y (-) x_{k+1})/dy
    // at y = next (identity but the 3x4 attitude block).
    const Eigen::Matrix<double, 4, 3> e = attitude_retract_jacobian(states_[k].segment<4>(kAttitude));
    const Eigen::Matrix<double, 3, 4> g =
        attitude_difference_jacobian(next.segment<4>(kAttitude), states_[k + 1].segment<4>(kAttitude));
    st.dynamics_state.topLeftCorner<kAttitude, kAttitude>() = a.topLeftCorner<kAttitude, kAttitude>();
    st.dynamics_state.topRightCorner<kAttitude, 3>().noalias() = a.topRightCorner<kAttitude, 4>() * e;
    st.dynamics_state.bottomLeftCorner<3, kAttitude>().noalias() = g * a.bottomLeftCorner<4, kAttitude>();
    st.dynamics_state.bottomRightCorner<3, 3>().noalias() = g * a.bottomRightCorner<4, 4>() * e;
    st.dynamics_input.topRows<kAttitude>() = b.topRows<kAttitude>();
    st.dynamics_input.bottomRows<3>().noalias() = g * b.bottomRows<4>();
    st.dynamics_offset = state_difference(next, states_[k + 1]);
    // Costs: the state term of stage 0 does not matter (x_0 is fixed) but is kept for cost().
    linearize_cost(k, st.state_hessian, st.state_gradient);
    const Input input_weight = input_weight_scale(k) * params_.input_weight;
    st.input_hessian = input_weight.asDiagonal();
    st.input_gradient = input_weight.cwiseProduct(inputs_[k] - reference_[k].input);
    st.cross_hessian.setZero();
    st.input_lower = input_lower_ - inputs_[k];
    st.input_upper = input_upper_ - inputs_[k];
  }
  linearize_cost(n, qp_.terminal_hessian, qp_.terminal_gradient);
}

Input Nmpc::feedback(const State& current) {
  // Embedding: the QP's fixed initial error state is the measured state against node 0.
  qp_.initial_state = state_difference(current, states_[0]);
  qp_result_ = qp_solver_.solve(qp_, qp_solution_);
  last_step_norm_ = 0;
  // A failed or non-finite QP leaves the iterate as it was (the previous plan, shifted).
  bool finite = !qp_result_.factorization_failed;
  for (int k = 0; k < horizon() && finite; ++k)
    finite = qp_solution_.inputs[k].allFinite() && qp_solution_.states[k + 1].allFinite();
  if (!finite) {
    states_[0] = current;
    return inputs_[0];
  }
  for (int k = 0; k < horizon(); ++k) {
    inputs_[k] += qp_solution_.inputs[k];
    last_step_norm_ = std::max(last_step_norm_, qp_solution_.inputs[k].cwiseAbs().maxCoeff());
  }
  states_[0] = current;
  for (int k = 1; k <= horizon(); ++k) {
    states_[k] = state_retract(states_[k], qp_solution_.states[k]);
    last_step_norm_ = std::max(last_step_norm_, qp_solution_.states[k].cwiseAbs().maxCoeff());
  }
  return inputs_[0];
}

void Nmpc::shift(double elapsed) {
  if (!(elapsed > 0) || elapsed > params_.step * (1 + 1e-12))
    throw std::invalid_argument("Nmpc::shift: elapsed must be in (0, step]");
  const double alpha = std::min(elapsed / params_.step, 1.0);
  const int n = horizon();
  // The last node moves towards its one-interval prediction under the last input.
  const State extrapolated = model_.rk4_step(states_[n], inputs_[n - 1], forces_, params_.step);
  for (int k = 0; k < n; ++k) states_[k] = interpolate(states_[k], states_[k + 1], alpha);
  states_[n] = interpolate(states_[n], extrapolated, alpha);
  for (int k = 0; k + 1 < n; ++k) inputs_[k] += alpha * (inputs_[k + 1] - inputs_[k]);
}

double Nmpc::cost() const {
  double total = 0;
  for (int k = 0; k <= horizon(); ++k) {
    const ErrorState r = state_difference(states_[k], reference_[k].state);
    total += 0.5 * state_weight_scale(k) * r.dot(params_.state_weight.cwiseProduct(r));
    if (k < horizon()) {
      const Input e = inputs_[k] - reference_[k].input;
      total += 0.5 * input_weight_scale(k) * e.dot(params_.input_weight.cwiseProduct(e));
    }
  }
  return total;
}

}  // namespace autotrans::nmpc
