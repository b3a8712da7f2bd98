#pragma once
// Minimum-energy two-point boundary value problem (OBVP) of a 3-D double integrator
// (payload position p, velocity v, input u = acceleration), used by the kinodynamic A*
// front end both as its heuristic and as the analytic "shot" to the goal.
//
// Problem: given start (p0, v0), goal position p1 with the goal at rest (v1 = 0), and the
// time weight lambda_T (m^2/s^4), minimise over the duration T and over u(.)
//     J(T) = integral_0^T |u|^2 dt + lambda_T T .
// For fixed T the optimal input is linear in t and the trajectory is the cubic
//     p(t) = p0 + v0 t + c2 t^2 + c3 t^3,
// with d = p1 - p0 - v0 T and e = v1 - v0 = -v0 (derivation in double_integrator_obvp.cpp):
//     c2 = (3 d - e T) / T^2 ,  c3 = (e T - 2 d) / T^3 ,
//     integral |u|^2 = 12 |d|^2 / T^3 - 12 d.e / T^2 + 4 |e|^2 / T
//                    = 12 |dp|^2 / T^3 - 12 dp.v0 / T^2 + 4 |v0|^2 / T ,  dp = p1 - p0.
// dJ/dT = 0 gives the quartic  lambda_T T^4 - 4 |v0|^2 T^2 + 24 dp.v0 T - 36 |dp|^2 = 0,
// whose best positive real root is the optimal duration.
// Units: metres, seconds; costs in m^2/s^3.
#include <Eigen/Core>

namespace autotrans::planner {

/// The cubic p(t) = p0 + v0 t + c2 t^2 + c3 t^3 on [0, duration] (world frame, m, s).
struct CubicSegment {
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  ///< p0, m
  Eigen::Vector3d start_velocity = Eigen::Vector3d::Zero();  ///< v0, m/s
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();              ///< m/s^2 (half the start acceleration)
  Eigen::Vector3d c3 = Eigen::Vector3d::Zero();              ///< m/s^3 (a sixth of the jerk)
  double duration = 0.0;                                     ///< s

  [[nodiscard]] Eigen::Vector3d position(double t) const;
  [[nodiscard]] Eigen::Vector3d velocity(double t) const;
  [[nodiscard]] Eigen::Vector3d acceleration(double t) const;
  [[nodiscard]] Eigen::Vector3d jerk() const { return 6.0 * c3; }
  /// integral_0^duration |acceleration|^2 dt, exact (m^2/s^3).
  [[nodiscard]] double control_effort() const;
  /// A primitive of constant acceleration u for `duration` seconds (c3 = 0).
  static CubicSegment constant_acceleration(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                            const Eigen::Vector3d& u, double duration);
};

/// J(T) = lambda_T T + 12|dp|^2/T^3 - 12 dp.v0/T^2 + 4|v0|^2/T for the goal at rest.
[[nodiscard]] double obvp_cost_at_rest(const Eigen::Vector3d& delta_position,
                                       const Eigen::Vector3d& start_velocity, double lambda_T,
                                       double duration);

/// Minimiser of J over T > 0 (the quartic above): optimal duration and cost.
struct ObvpOptimum {
  double duration = 0.0;  ///< s; 0 when start already equals the goal at rest
  double cost = 0.0;      ///< J at that duration
};
[[nodiscard]] ObvpOptimum optimal_obvp_to_rest(const Eigen::Vector3d& delta_position,
                                               const Eigen::Vector3d& start_velocity,
                                               double lambda_T);

/// The fixed-duration optimal cubic from (p0, v0) to p1 at rest.
[[nodiscard]] CubicSegment obvp_cubic_to_rest(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                              const Eigen::Vector3d& p1, double duration);

}  // namespace autotrans::planner
