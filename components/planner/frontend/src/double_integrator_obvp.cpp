// Closed forms of the double-integrator OBVP; see the header for the problem statement.
#include "autotrans/planner/double_integrator_obvp.hpp"

#include <algorithm>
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

namespace {

/// Largest real root of x^3 + a x^2 + b x + c (Cardano / trigonometric form, Newton-polished).
double largest_cubic_root(double a, double b, double c) {
  // x = y - a/3 gives y^3 + P y + Q = 0.
  const double P = b - a * a / 3.0;
  const double Q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double discriminant = 0.25 * Q * Q + P * P * P / 27.0;
  double y;
  if (discriminant > 0.0) {
    const double root = std::sqrt(discriminant);
    y = std::cbrt(-0.5 * Q + root) + std::cbrt(-0.5 * Q - root);
  } else if (P < 0.0) {  // three real roots; k = 0 of 2 sqrt(-P/3) cos(phi/3 - 2 pi k / 3)
    const double radius = std::sqrt(-P / 3.0);
    const double cos_phi = std::clamp(-0.5 * Q / (radius * radius * radius), -1.0, 1.0);
    y = 2.0 * radius * std::cos(std::acos(cos_phi) / 3.0);
  } else {
    y = 0.0;  // P = Q = 0: triple root
  }
  double x = y - a / 3.0;
  for (int iter = 0; iter < 2; ++iter) {
    const double f = ((x + a) * x + b) * x + c;
    const double df = (3.0 * x + 2.0 * a) * x + b;
    if (df == 0.0) break;
    x -= f / df;
  }
  return x;
}

}  // namespace

ObvpOptimum optimal_obvp_to_rest(const Eigen::Vector3d& delta_position,
                                 const Eigen::Vector3d& start_velocity, double lambda_T) {
  const double dp2 = delta_position.squaredNorm();
  const double dpv = delta_position.dot(start_velocity);
  const double v2 = start_velocity.squaredNorm();
  if (dp2 == 0.0 && v2 == 0.0) return {0.0, 0.0};
  // Stationarity of J, divided by lambda_T: the depressed quartic T^4 + p T^2 + q T + r = 0.
  const double p = -4.0 * v2 / lambda_T;
  const double q = 24.0 * dpv / lambda_T;
  const double r = -36.0 * dp2 / lambda_T;  // <= 0, so a positive root always exists
  double candidates[4];
  int count = 0;
  const auto add_quadratic_roots = [&](double b, double c) {  // T^2 + b T + c = 0
    const double discriminant = b * b - 4.0 * c;
    if (discriminant < 0.0) return;
    const double root = std::sqrt(discriminant);
    candidates[count++] = 0.5 * (-b + root);
    candidates[count++] = 0.5 * (-b - root);
  };
  // Ferrari: with m solving 8 m^3 + 8 p m^2 + (2 p^2 - 8 r) m - q^2 = 0 and s = sqrt(2 m),
  //   T^4 + p T^2 + q T + r = (T^2 - s T + p/2 + m + q/(2s)) (T^2 + s T + p/2 + m - q/(2s)).
  // The resolvent is <= 0 at m = 0 and grows without bound, so its largest root is >= 0.
  const double m = largest_cubic_root(p, 0.25 * p * p - r, -0.125 * q * q);
  if (m > 1e-14 * (std::abs(p) + std::sqrt(std::abs(r)) + 1.0)) {
    const double s = std::sqrt(2.0 * m);
    add_quadratic_roots(-s, 0.5 * p + m + 0.5 * q / s);
    add_quadratic_roots(s, 0.5 * p + m - 0.5 * q / s);
  } else {  // q ~ 0: biquadratic, T^2 = (-p + sqrt(p^2 - 4 r)) / 2
    candidates[count++] = std::sqrt(0.5 * (-p + std::sqrt(p * p - 4.0 * r)));
  }

  ObvpOptimum best{0.0, std::numeric_limits<double>::infinity()};
  for (int i = 0; i < count; ++i) {
    double T = candidates[i];
    if (!(T > 0.0)) continue;
    for (int iter = 0; iter < 2; ++iter) {  // Newton on the quartic removes rounding error
      const double f = ((T * T + p) * T + q) * T + r;
      const double df = (4.0 * T * T + 2.0 * p) * T + q;
      if (df == 0.0) break;
      const double next = T - f / df;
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
