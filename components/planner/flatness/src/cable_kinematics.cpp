#include "cable_kinematics.hpp"

namespace autotrans::planner::detail {

NormalizedDerivatives normalized_derivatives(const Eigen::Vector3d& w, const Eigen::Vector3d& w_dot,
                                             const Eigen::Vector3d& w_ddot) {
  NormalizedDerivatives k;
  k.w = w;
  k.w_dot = w_dot;
  k.w_ddot = w_ddot;
  k.norm = w.norm();
  k.unit = w / k.norm;
  k.norm_dot = k.unit.dot(w_dot);
  k.unit_dot = (w_dot - k.norm_dot * k.unit) / k.norm;
  k.norm_ddot = k.unit_dot.dot(w_dot) + k.unit.dot(w_ddot);
  k.unit_ddot = (w_ddot - k.norm_ddot * k.unit - 2.0 * k.norm_dot * k.unit_dot) / k.norm;
  return k;
}

Eigen::Vector3d normalized_third_derivative(const NormalizedDerivatives& k,
                                            const Eigen::Vector3d& w_dddot) {
  const double norm_dddot =
      k.unit_ddot.dot(k.w_dot) + 2.0 * k.unit_dot.dot(k.w_ddot) + k.unit.dot(w_dddot);
  return (w_dddot - norm_dddot * k.unit - 3.0 * k.norm_ddot * k.unit_dot -
          3.0 * k.norm_dot * k.unit_ddot) /
         k.norm;
}

// Adjoint of normalized_derivatives, statement by statement in reverse order.
void normalized_derivatives_backward(const NormalizedDerivatives& k, const Eigen::Vector3d& grad_unit,
                                     const Eigen::Vector3d& grad_unit_dot,
                                     const Eigen::Vector3d& grad_unit_ddot, double grad_norm,
                                     Eigen::Vector3d& grad_w, Eigen::Vector3d& grad_w_dot,
                                     Eigen::Vector3d& grad_w_ddot) {
  const double inv_norm = 1.0 / k.norm;
  Eigen::Vector3d bar_unit = grad_unit;
  Eigen::Vector3d bar_unit_dot = grad_unit_dot;
  double bar_norm = grad_norm;
  double bar_norm_dot = 0.0;

  // unit_ddot = (w_ddot - norm_ddot unit - 2 norm_dot unit_dot) / norm
  const Eigen::Vector3d scaled = grad_unit_ddot * inv_norm;
  grad_w_ddot += scaled;
  const double bar_norm_ddot = -k.unit.dot(scaled);
  bar_unit -= k.norm_ddot * scaled;
  bar_norm_dot -= 2.0 * k.unit_dot.dot(scaled);
  bar_unit_dot -= 2.0 * k.norm_dot * scaled;
  bar_norm -= k.unit_ddot.dot(scaled);

  // norm_ddot = unit_dot . w_dot + unit . w_ddot
  bar_unit_dot += bar_norm_ddot * k.w_dot;
  grad_w_dot += bar_norm_ddot * k.unit_dot;
  bar_unit += bar_norm_ddot * k.w_ddot;
  grad_w_ddot += bar_norm_ddot * k.unit;

  // unit_dot = (w_dot - norm_dot unit) / norm
  const Eigen::Vector3d scaled_dot = bar_unit_dot * inv_norm;
  grad_w_dot += scaled_dot;
  bar_norm_dot -= k.unit.dot(scaled_dot);
  bar_unit -= k.norm_dot * scaled_dot;
  bar_norm -= k.unit_dot.dot(scaled_dot);

  // norm_dot = unit . w_dot
  bar_unit += bar_norm_dot * k.w_dot;
  grad_w_dot += bar_norm_dot * k.unit;

  // unit = w / norm, norm = |w|: d unit = (I - u u^T) dw / n, d norm = u . dw
  grad_w += (bar_unit - k.unit * k.unit.dot(bar_unit)) * inv_norm + bar_norm * k.unit;
}

}  // namespace autotrans::planner::detail
