#pragma once
// Time derivatives of a normalised vector u(t) = w(t) / |w(t)| and their reverse
// mode. Used for the cable direction (w = a_L + g e_z, rho = -u) and for the body
// z axis (w = thrust vector). Internal to autotrans_flatness.
//
// Writing w = n u with n = |w| and differentiating k times gives the recursion
//   n'   = u . w'                      u'   = (w'   - n' u) / n
//   n''  = u' . w' + u . w''           u''  = (w''  - n'' u - 2 n' u') / n
//   n''' = u'' . w' + 2 u' . w'' + u . w'''
//                                      u''' = (w''' - n''' u - 3 n'' u' - 3 n' u'') / n
// (the binomial expansion of d^k/dt^k (n u) = w^(k) solved for the highest u term).
#include <Eigen/Core>

namespace autotrans::planner::detail {

struct NormalizedDerivatives {
  Eigen::Vector3d w, w_dot, w_ddot;  // the input vector and its derivatives
  double norm = 0.0, norm_dot = 0.0, norm_ddot = 0.0;
  Eigen::Vector3d unit, unit_dot, unit_ddot;
};

// Requires |w| > 0.
NormalizedDerivatives normalized_derivatives(const Eigen::Vector3d& w, const Eigen::Vector3d& w_dot,
                                             const Eigen::Vector3d& w_ddot);

// u''' given the second-order result and w'''.
Eigen::Vector3d normalized_third_derivative(const NormalizedDerivatives& k,
                                            const Eigen::Vector3d& w_dddot);

// Reverse mode of normalized_derivatives: given dL/du, dL/du', dL/du'', dL/dn,
// ADDS dL/dw, dL/dw', dL/dw'' to the three outputs.
void normalized_derivatives_backward(const NormalizedDerivatives& k, const Eigen::Vector3d& grad_unit,
                                     const Eigen::Vector3d& grad_unit_dot,
                                     const Eigen::Vector3d& grad_unit_ddot, double grad_norm,
                                     Eigen::Vector3d& grad_w, Eigen::Vector3d& grad_w_dot,
                                     Eigen::Vector3d& grad_w_ddot);

}  // namespace autotrans::planner::detail
