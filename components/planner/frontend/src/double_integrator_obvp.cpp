// Closed forms of the double-integrator OBVP; see the header for the problem statement.
#include "autotrans/planner/double_integrator_obvp.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace autotrans::planner {

Eigen::Vector3d CubicSegment::position(double t) const {
  return start_position + t * (start_velocity + t * (c2 + t * c3));
}

Eigen::Vector3d CubicSegment::velocity(double t) const {
  return start_velocity + t * (2.0 * c2 + 3.0 * t * c3);
}

Eigen::Vector3d CubicSegment::acceleration(double t) const { return 2.0 * c2 + 6.0 * t * c3; }

double CubicSegment::control_effort() const {
  // a(t) = 2 c2 + 6 c3 t  =>  integral_0^T |a|^2 = 4|c2|^2 T + 12 c2.c3 T^2 + 12 |c3|^2 T^3.
  const double T = duration;
  return T * (4.0 * c2.squaredNorm() + T * (12.0 * c2.dot(c3) + T * 12.0 * c3.squaredNorm()));
}

CubicSegment CubicSegment::constant_acceleration(const Eigen::Vector3d& p0,
                                                 const Eigen::Vector3d& v0,
                                                 const Eigen::Vector3d& u, double duration) {
  CubicSegment segment;
  segment.start_position = p0;
  segment.start_velocity = v0;
  segment.c2 = 0.5 * u;  // p(t) = p0 + v0 t + u t^2 / 2
  segment.c3.setZero();
  segment.duration = duration;
  return segment;
}

double obvp_cost_at_rest(const Eigen::Vector3d& delta_position,
                         const Eigen::Vector3d& start_velocity, double lambda_T,
                         double duration) {
  const double T = duration;
  // J(T) = lambda_T T + 12|dp|^2/T^3 - 12 dp.v0/T^2 + 4|v0|^2/T (header derivation).
  return lambda_T * T + 12.0 * delta_position.squaredNorm() / (T * T * T) -
         12.0 * delta_position.dot(start_velocity) / (T * T) +
         4.0 * start_velocity.squaredNorm() / T;
}

ObvpOptimum optimal_obvp_to_rest(const Eigen::Vector3d& delta_position,
                                 const Eigen::Vector3d& start_velocity, double lambda_T) {
  const double dp2 = delta_position.squaredNorm();
  const double dpv = delta_position.dot(start_velocity);
  const double v2 = start_velocity.squaredNorm();
  if (dp2 == 0.0 && v2 == 0.0) return {0.0, 0.0};
  // Stationarity of J: lambda_T T^4 + 0 T^3 - 4 v2 T^2 + 24 dpv T - 36 dp2 = 0.
  // Monic coefficients a3..a0 and the companion matrix whose eigenvalues are the roots
  // (fixed 4x4, no heap allocation).
  const double a3 = 0.0;
  const double a2 = -4.0 * v2 / lambda_T;
  const double a1 = 24.0 * dpv / lambda_T;
  const double a0 = -36.0 * dp2 / lambda_T;
  Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
  companion(1, 0) = 1.0;
  companion(2, 1) = 1.0;
  companion(3, 2) = 1.0;
  companion(0, 3) = -a0;
  companion(1, 3) = -a1;
  companion(2, 3) = -a2;
  companion(3, 3) = -a3;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(companion, false);
  const auto& roots = solver.eigenvalues();

  ObvpOptimum best{0.0, std::numeric_limits<double>::infinity()};
  for (int i = 0; i < 4; ++i) {
    double T = roots(i).real();
    // Accept near-real roots; Newton steps on the quartic remove the eigen-solver error.
    if (T <= 0.0 || std::abs(roots(i).imag()) > 1e-6 * std::max(1.0, std::abs(T))) continue;
    for (int iter = 0; iter < 3; ++iter) {
      const double q = (((T + a3) * T + a2) * T + a1) * T + a0;
      const double dq = ((4.0 * T + 3.0 * a3) * T + 2.0 * a2) * T + a1;
      if (dq == 0.0) break;
      const double next = T - q / dq;
      if (!(next > 0.0)) break;
      T = next;
    }
    const double cost = obvp_cost_at_rest(delta_position, start_velocity, lambda_T, T);
    if (cost < best.cost) best = {T, cost};
  }
  return best;
}

CubicSegment obvp_cubic_to_rest(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                const Eigen::Vector3d& p1, double duration) {
  const double T = duration;
  // Boundary conditions p(T) = p1, v(T) = 0 on p0 + v0 t + c2 t^2 + c3 t^3:
  //   c2 T^2 + c3 T^3 = d,  2 c2 T + 3 c3 T^2 = e,  d = p1 - p0 - v0 T,  e = -v0
  //   => c3 = (e T - 2 d) / T^3,  c2 = (3 d - e T) / T^2.
  const Eigen::Vector3d d = p1 - p0 - v0 * T;
  const Eigen::Vector3d e = -v0;
  CubicSegment segment;
  segment.start_position = p0;
  segment.start_velocity = v0;
  segment.c2 = (3.0 * d - e * T) / (T * T);
  segment.c3 = (e * T - 2.0 * d) / (T * T * T);
  segment.duration = T;
  return segment;
}

}  // namespace autotrans::planner
