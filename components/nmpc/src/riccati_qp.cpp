#include "autotrans/nmpc/riccati_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::nmpc {

// Per-stage workspace. Index k holds what belongs to stage k (inputs u_k, dynamics
// producing x_{k+1}) and to the state x_k (stationarity in x_k, k >= 1).
struct RiccatiQpSolver::StageWork {
  QpInputVector lower_mask, upper_mask;        // 1 where the bound is finite, else 0
  QpInputVector lower_bound, upper_bound;      // the bounds, 0 where infinite (masked out)
  QpInputVector lower_slack, upper_slack;      // s_l = u - lower, s_u = upper - u (1 where unbounded)
  QpInputVector input_residual;                // R u + S x + r + B' pi - lambda_l + lambda_u
  QpStateVector state_residual;                // Q x + q + S' u + A' pi_k - pi_{k-1}  (for x_k)
  QpStateVector dynamics_residual;             // A x + B u + c - x_{k+1}
  QpInputVector lower_slack_residual, upper_slack_residual;  // u - lower - s_l, upper - u - s_u
  Eigen::LLT<QpInputMatrix> input_factor;      // R~ + B' P B
  QpInputStateMatrix feedback_gain;            // K_k
  QpInputStateMatrix cross_term;               // S + B' P A
  QpInputVector feedforward;                   // k_k
  QpStateVector step_state, step_costate;
  QpInputVector step_input, step_lower_slack, step_upper_slack, step_lower_multiplier, step_upper_multiplier;
  QpInputVector affine_lower_product, affine_upper_product;  // ds_aff * dlambda_aff
};

QpProblem::QpProblem(int horizon) : stages(static_cast<size_t>(std::max(horizon, 0))) {
  if (horizon < 1) throw std::invalid_argument("QpProblem.horizon must be at least 1");
}

QpSolution::QpSolution(int horizon)
    : states(static_cast<size_t>(horizon + 1), QpStateVector::Zero()),
      inputs(static_cast<size_t>(horizon), QpInputVector::Zero()),
      costates(static_cast<size_t>(horizon), QpStateVector::Zero()),
      lower_multipliers(static_cast<size_t>(horizon), QpInputVector::Zero()),
      upper_multipliers(static_cast<size_t>(horizon), QpInputVector::Zero()) {}

void QpSettings::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("QpSettings.max_iterations must be at least 1");
  if (!(tolerance > 0)) throw std::invalid_argument("QpSettings.tolerance must be positive");
  if (!(initial_complementarity > 0))
    throw std::invalid_argument("QpSettings.initial_complementarity must be positive");
}

RiccatiQpSolver::RiccatiQpSolver(int horizon, const QpSettings& settings)
    : horizon_(horizon), settings_(settings) {
  if (horizon < 1) throw std::invalid_argument("RiccatiQpSolver horizon must be at least 1");
  settings_.validate();
  work_.resize(static_cast<size_t>(horizon + 1));
  cost_to_go_.resize(static_cast<size_t>(horizon + 1));
  cost_to_go_gradient_.resize(static_cast<size_t>(horizon + 1));
}

RiccatiQpSolver::~RiccatiQpSolver() = default;
RiccatiQpSolver::RiccatiQpSolver(RiccatiQpSolver&&) noexcept = default;
RiccatiQpSolver& RiccatiQpSolver::operator=(RiccatiQpSolver&&) noexcept = default;

void RiccatiQpSolver::compute_residuals(const QpProblem& problem, const QpSolution& s) {
  const int n = horizon_;
  for (int k = 0; k < n; ++k) {
    const QpStage& st = problem.stages[k];
    StageWork& w = work_[k];
    w.input_residual.noalias() = st.input_hessian * s.inputs[k] + st.cross_hessian * s.states[k];
    w.input_residual += st.input_gradient + st.dynamics_input.transpose() * s.costates[k] -
                        s.lower_multipliers[k] + s.upper_multipliers[k];
    w.dynamics_residual.noalias() = st.dynamics_state * s.states[k] + st.dynamics_input * s.inputs[k];
    w.dynamics_residual += st.dynamics_offset - s.states[k + 1];
    w.lower_slack_residual = (s.inputs[k] - w.lower_bound - w.lower_slack).cwiseProduct(w.lower_mask);
    w.upper_slack_residual = (w.upper_bound - s.inputs[k] - w.upper_slack).cwiseProduct(w.upper_mask);
    if (k >= 1) {
      w.state_residual.noalias() = st.state_hessian * s.states[k] + st.cross_hessian.transpose() * s.inputs[k];
      w.state_residual += st.state_gradient + st.dynamics_state.transpose() * s.costates[k] - s.costates[k - 1];
    }
  }
  work_[n].state_residual.noalias() = problem.terminal_hessian * s.states[n];
  work_[n].state_residual += problem.terminal_gradient - s.costates[n - 1];
}

bool RiccatiQpSolver::factorize(const QpProblem& problem, const QpSolution& s) {
  // Backward Riccati recursion on the matrices (independent of the right-hand side):
  //   R_e = R~ + B'PB, S_e = S + B'PA, K = -R_e^-1 S_e,
  //   P_k = Q + A'PA + S_e' K,  P_N = Q_N.
  const int n = horizon_;
  cost_to_go_[n] = problem.terminal_hessian;
  QpStateMatrix pa;
  QpStateInputMatrix pb;
  for (int k = n - 1; k >= 0; --k) {
    const QpStage& st = problem.stages[k];
    StageWork& w = work_[k];
    const QpStateMatrix& p = cost_to_go_[k + 1];
    pb.noalias() = p * st.dynamics_input;
    QpInputMatrix reduced = st.input_hessian;
    reduced.noalias() += st.dynamics_input.transpose() * pb;
    // Barrier Hessian diag(lambda_l / s_l + lambda_u / s_u).
    reduced.diagonal() += s.lower_multipliers[k].cwiseQuotient(w.lower_slack).cwiseProduct(w.lower_mask) +
                          s.upper_multipliers[k].cwiseQuotient(w.upper_slack).cwiseProduct(w.upper_mask);
    w.input_factor.compute(reduced);
    if (w.input_factor.info() != Eigen::Success) return false;
    if (k == 0) break;  // x_0 is fixed: no gain or cost-to-go needed at stage 0
    w.cross_term = st.cross_hessian;
    w.cross_term.noalias() += pb.transpose() * st.dynamics_state;
    w.feedback_gain = -w.input_factor.solve(w.cross_term);
    pa.noalias() = p * st.dynamics_state;
    QpStateMatrix& next = cost_to_go_[k];
    next = st.state_hessian;
    next.noalias() += st.dynamics_state.transpose() * pa;
    next.noalias() += w.cross_term.transpose() * w.feedback_gain;
    next = 0.5 * (next + next.transpose()).eval();
  }
  return true;
}

void RiccatiQpSolver::solve_newton(const QpProblem& problem, const QpSolution& s, double sigma_mu, bool corrector) {
  const int n = horizon_;
  // Complementarity residuals r_c = lambda s (+ ds_aff dlambda_aff) - sigma mu (0 where unbounded).
  auto complementarity_residuals = [&](int k, QpInputVector& lower_c, QpInputVector& upper_c) {
    const StageWork& w = work_[k];
    lower_c = (s.lower_multipliers[k].cwiseProduct(w.lower_slack) - QpInputVector::Constant(sigma_mu))
                  .cwiseProduct(w.lower_mask);
    upper_c = (s.upper_multipliers[k].cwiseProduct(w.upper_slack) - QpInputVector::Constant(sigma_mu))
                  .cwiseProduct(w.upper_mask);
    if (corrector) {
      lower_c += w.affine_lower_product;
      upper_c += w.affine_upper_product;
    }
  };
  // LQ input gradient after eliminating slacks and multipliers:
  //   g_u = r_u + (r_cl + lambda_l r_sl)/s_l - (r_cu + lambda_u r_su)/s_u.
  auto input_gradient = [&](int k, const QpInputVector& lower_c, const QpInputVector& upper_c) {
    const StageWork& w = work_[k];
    return QpInputVector(w.input_residual +
                         (lower_c + s.lower_multipliers[k].cwiseProduct(w.lower_slack_residual)).cwiseQuotient(w.lower_slack) -
                         (upper_c + s.upper_multipliers[k].cwiseProduct(w.upper_slack_residual)).cwiseQuotient(w.upper_slack));
  };
  // Backward pass on the vectors: w = P r_pi + p, k_k = -R_e^-1 (g_u + B'w), p_k = g_x + A'w + S_e' k_k.
  cost_to_go_gradient_[n] = work_[n].state_residual;
  QpInputVector lower_c, upper_c;
  for (int k = n - 1; k >= 0; --k) {
    const QpStage& st = problem.stages[k];
    StageWork& w = work_[k];
    QpStateVector next_value = cost_to_go_gradient_[k + 1];
    next_value.noalias() += cost_to_go_[k + 1] * w.dynamics_residual;
    complementarity_residuals(k, lower_c, upper_c);
    QpInputVector g = input_gradient(k, lower_c, upper_c);
    g.noalias() += st.dynamics_input.transpose() * next_value;
    w.feedforward = -w.input_factor.solve(g);
    if (k == 0) break;
    QpStateVector& p = cost_to_go_gradient_[k];
    p = w.state_residual;
    p.noalias() += st.dynamics_state.transpose() * next_value;
    p.noalias() += w.cross_term.transpose() * w.feedforward;
  }
  // Forward rollout from dx_0 = 0, then slacks and multipliers.
  work_[0].step_state.setZero();
  for (int k = 0; k < n; ++k) {
    const QpStage& st = problem.stages[k];
    StageWork& w = work_[k];
    w.step_input = w.feedforward;
    if (k > 0) w.step_input.noalias() += w.feedback_gain * w.step_state;
    QpStateVector& next = work_[k + 1].step_state;
    next = w.dynamics_residual;
    next.noalias() += st.dynamics_state * w.step_state + st.dynamics_input * w.step_input;
    w.step_costate = cost_to_go_gradient_[k + 1];
    w.step_costate.noalias() += cost_to_go_[k + 1] * next;
    complementarity_residuals(k, lower_c, upper_c);
    w.step_lower_slack = (w.lower_slack_residual + w.step_input).cwiseProduct(w.lower_mask);
    w.step_upper_slack = (w.upper_slack_residual - w.step_input).cwiseProduct(w.upper_mask);
    w.step_lower_multiplier =
        -(lower_c + s.lower_multipliers[k].cwiseProduct(w.step_lower_slack)).cwiseQuotient(w.lower_slack);
    w.step_upper_multiplier =
        -(upper_c + s.upper_multipliers[k].cwiseProduct(w.step_upper_slack)).cwiseQuotient(w.upper_slack);
  }
}

double RiccatiQpSolver::max_step(const QpSolution& s) const {
  // Largest alpha in (0, 1] keeping slacks and multipliers non-negative.
  double alpha = 1.0;
  auto limit = [&alpha](const QpInputVector& value, const QpInputVector& step, const QpInputVector& mask) {
    for (int i = 0; i < kQpInputSize; ++i)
      if (mask(i) > 0 && step(i) < 0) alpha = std::min(alpha, -value(i) / step(i));
  };
  for (int k = 0; k < horizon_; ++k) {
    const StageWork& w = work_[k];
    limit(w.lower_slack, w.step_lower_slack, w.lower_mask);
    limit(w.upper_slack, w.step_upper_slack, w.upper_mask);
    limit(s.lower_multipliers[k], w.step_lower_multiplier, w.lower_mask);
    limit(s.upper_multipliers[k], w.step_upper_multiplier, w.upper_mask);
  }
  return alpha;
}

QpResult RiccatiQpSolver::solve(const QpProblem& problem, QpSolution& s) {
  if (problem.horizon() != horizon_ || static_cast<int>(s.inputs.size()) != horizon_)
    throw std::invalid_argument("RiccatiQpSolver::solve: horizon mismatch");
  const int n = horizon_;
  // Initial point: inputs at 0 pushed inside the box, states rolled out, multipliers mu_0 / s.
  int bounded = 0;
  s.states[0] = problem.initial_state;
  for (int k = 0; k < n; ++k) {
    const QpStage& st = problem.stages[k];
    StageWork& w = work_[k];
    for (int i = 0; i < kQpInputSize; ++i) {
      const double lo = st.input_lower(i), hi = st.input_upper(i);
      if (std::isfinite(lo) && std::isfinite(hi) && !(lo < hi))
        throw std::invalid_argument("RiccatiQpSolver::solve: input_lower must be below input_upper");
      w.lower_mask(i) = std::isfinite(lo) ? 1.0 : 0.0;
      w.upper_mask(i) = std::isfinite(hi) ? 1.0 : 0.0;
      w.lower_bound(i) = std::isfinite(lo) ? lo : 0.0;
      w.upper_bound(i) = std::isfinite(hi) ? hi : 0.0;
      double u = 0;
      const double margin = std::isfinite(lo) && std::isfinite(hi) ? 0.1 * (hi - lo) : 1.0;
      if (std::isfinite(lo)) u = std::max(u, lo + margin);
      if (std::isfinite(hi)) u = std::min(u, hi - margin);
      if (std::isfinite(lo) && std::isfinite(hi) && (u < lo || u > hi)) u = 0.5 * (lo + hi);
      s.inputs[k](i) = u;
      w.lower_slack(i) = std::isfinite(lo) ? u - lo : 1.0;
      w.upper_slack(i) = std::isfinite(hi) ? hi - u : 1.0;
    }
    bounded += static_cast<int>(w.lower_mask.sum() + w.upper_mask.sum());
    s.lower_multipliers[k] = (settings_.initial_complementarity * w.lower_mask).cwiseQuotient(w.lower_slack);
    s.upper_multipliers[k] = (settings_.initial_complementarity * w.upper_mask).cwiseQuotient(w.upper_slack);
    s.states[k + 1] = st.dynamics_state * s.states[k] + st.dynamics_input * s.inputs[k] + st.dynamics_offset;
    s.costates[k].setZero();
  }

  auto complementarity = [&]() {
    if (bounded == 0) return 0.0;
    double sum = 0;
    for (int k = 0; k < n; ++k)
      sum += s.lower_multipliers[k].dot(work_[k].lower_slack.cwiseProduct(work_[k].lower_mask)) +
             s.upper_multipliers[k].dot(work_[k].upper_slack.cwiseProduct(work_[k].upper_mask));
    return sum / bounded;
  };
  auto residual_norm = [&]() {
    double r = work_[n].state_residual.cwiseAbs().maxCoeff();
    for (int k = 0; k < n; ++k) {
      const StageWork& w = work_[k];
      r = std::max({r, w.input_residual.cwiseAbs().maxCoeff(), w.dynamics_residual.cwiseAbs().maxCoeff(),
                    w.lower_slack_residual.cwiseAbs().maxCoeff(), w.upper_slack_residual.cwiseAbs().maxCoeff()});
      if (k > 0) r = std::max(r, w.state_residual.cwiseAbs().maxCoeff());
    }
    return r;
  };
  auto apply_step = [&](double alpha) {
    for (int k = 0; k < n; ++k) {
      StageWork& w = work_[k];
      s.inputs[k] += alpha * w.step_input;
      s.states[k + 1] += alpha * work_[k + 1].step_state;
      s.costates[k] += alpha * w.step_costate;
      w.lower_slack += alpha * w.step_lower_slack;
      w.upper_slack += alpha * w.step_upper_slack;
      s.lower_multipliers[k] += alpha * w.step_lower_multiplier;
      s.upper_multipliers[k] += alpha * w.step_upper_multiplier;
    }
  };

  QpResult result;
  for (int iteration = 0; iteration <= settings_.max_iterations; ++iteration) {
    compute_residuals(problem, s);
    result.residual = residual_norm();
    result.complementarity = complementarity();
    result.iterations = iteration;
    if (result.residual < settings_.tolerance && result.complementarity < settings_.tolerance) {
      result.converged = true;
      break;
    }
    if (iteration == settings_.max_iterations) break;
    if (!factorize(problem, s)) {
      result.factorization_failed = true;
      break;
    }
    if (bounded == 0) {  // a pure equality-constrained QP: one Newton step is exact
      solve_newton(problem, s, 0.0, false);
      apply_step(1.0);
      continue;
    }
    // Predictor (affine scaling) step.
    const double mu = result.complementarity;
    solve_newton(problem, s, 0.0, false);
    const double alpha_affine = max_step(s);
    double affine_sum = 0;
    for (int k = 0; k < n; ++k) {
      StageWork& w = work_[k];
      affine_sum += (s.lower_multipliers[k] + alpha_affine * w.step_lower_multiplier)
                        .dot((w.lower_slack + alpha_affine * w.step_lower_slack).cwiseProduct(w.lower_mask)) +
                    (s.upper_multipliers[k] + alpha_affine * w.step_upper_multiplier)
                        .dot((w.upper_slack + alpha_affine * w.step_upper_slack).cwiseProduct(w.upper_mask));
      w.affine_lower_product = w.step_lower_slack.cwiseProduct(w.step_lower_multiplier);
      w.affine_upper_product = w.step_upper_slack.cwiseProduct(w.step_upper_multiplier);
    }
    const double sigma = std::pow(std::clamp(affine_sum / bounded / mu, 0.0, 1.0), 3);
    // Corrector with centring sigma mu (Mehrotra), same factorisation.
    solve_newton(problem, s, sigma * mu, true);
    apply_step(std::min(1.0, 0.995 * max_step(s)));
  }
  return result;
}

}  // namespace autotrans::nmpc
