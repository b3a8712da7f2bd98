#include "autotrans/indi/rotor_allocation.hpp"

#include <algorithm>
#include <cmath>

namespace autotrans::indi {

namespace {

struct Interval {
  double lower, upper;
};

// lambda with min^2 <= p_i + lambda s_i <= max^2 for rotor i (s_i = +-1).
Interval rotor_interval(double p, double spin, double squared_min, double squared_max) {
  return spin > 0 ? Interval{squared_min - p, squared_max - p} : Interval{p - squared_max, p - squared_min};
}

}  // namespace

RotorAllocator::RotorAllocator(const PropellerModel& model) : model_(model) {}

Allocation RotorAllocator::allocate(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds) const {
  const PropellerParams& p = model_.params();
  return solve(wrench, current_speeds, p.rotor_inertia / p.time_constant);
}

Allocation RotorAllocator::allocate(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds,
                                    double time_constant, double scale) const {
  return solve(wrench, current_speeds, scale * model_.params().rotor_inertia / time_constant);
}

Allocation RotorAllocator::allocate_steady(const Eigen::Vector4d& wrench) const {
  return solve(wrench, Eigen::Vector4d::Zero(), 0.0);
}

double RotorAllocator::max_roll_pitch_scale(const Eigen::Vector4d& p_thrust, const Eigen::Vector4d& p_roll_pitch) const {
  const PropellerParams& params = model_.params();
  const double squared_min = params.min_speed * params.min_speed, squared_max = params.max_speed * params.max_speed;
  const Eigen::Vector4d& s = model_.spin();
  // With p = p_thrust + beta p_roll_pitch both bounds of rotor i move by -s_i p_roll_pitch_i beta.
  // Non-empty intersection <=> lower_i(beta) <= upper_j(beta) for all i, j:
  //     (lower_i(0) - upper_j(0)) + beta (s_j q_j - s_i q_i) <= 0.
  double beta = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double lower = rotor_interval(p_thrust(i), s(i), squared_min, squared_max).lower;
    for (int j = 0; j < 4; ++j) {
      if (i == j) continue;
      const double offset = lower - rotor_interval(p_thrust(j), s(j), squared_min, squared_max).upper;
      const double slope = s(j) * p_roll_pitch(j) - s(i) * p_roll_pitch(i);
      if (offset > 0) return 0.0;  // only by rounding: the clamped collective alone is feasible
      if (slope > 0) beta = std::min(beta, -offset / slope);
    }
  }
  return beta;
}

double RotorAllocator::solve_yaw(const Eigen::Vector4d& p, const Eigen::Vector4d& current_speeds, double c,
                                 double target, double lower, double upper) const {
  const double k_m = model_.params().drag_coefficient;
  const Eigen::Vector4d& s = model_.spin();
  if (c == 0) return std::clamp(-target / (4.0 * k_m), lower, upper);  // tau_z = -4 k_m lambda
  const double squared_max = model_.params().max_speed * model_.params().max_speed;
  const double floor = 1e-12 * squared_max;
  // F(lambda) = tau_z(lambda) - target, strictly decreasing; F' < 0.
  auto residual = [&](double lambda, double* slope) {
    double torque = -4.0 * k_m * lambda, derivative = -4.0 * k_m;
    for (int i = 0; i < 4; ++i) {
      const double u = std::max(p(i) + lambda * s(i), 0.0);
      torque -= c * s(i) * (std::sqrt(u) - current_speeds(i));
      derivative -= c / (2.0 * std::sqrt(std::max(u, floor)));  // s_i^2 = 1
    }
    if (slope) *slope = derivative;
    return torque - target;
  };
  if (residual(lower, nullptr) <= 0) return lower;  // even the largest yaw torque is not enough
  if (residual(upper, nullptr) >= 0) return upper;
  double lambda = std::clamp(0.0, lower, upper);
  const double tolerance = 1e-13 * squared_max;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double slope = 0;
    const double value = residual(lambda, &slope);
    if (value > 0) lower = lambda; else upper = lambda;
    double next = lambda - value / slope;
    if (!(next > lower && next < upper)) next = 0.5 * (lower + upper);  // Newton left the bracket: bisect
    const double step = std::abs(next - lambda);
    lambda = next;
    if (step <= tolerance || upper - lower <= tolerance) break;
  }
  return lambda;
}

Allocation RotorAllocator::solve(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds, double c) const {
  const PropellerParams& params = model_.params();
  const double squared_min = params.min_speed * params.min_speed, squared_max = params.max_speed * params.max_speed;
  const Eigen::Vector4d& s = model_.spin();
  const Eigen::Matrix4d& g1_inverse = model_.g1_inverse();
  Allocation out;

  // 1. collective
  const double thrust_low = 4.0 * params.thrust_coefficient * squared_min;
  const double thrust_high = 4.0 * params.thrust_coefficient * squared_max;
  const double thrust = std::clamp(wrench(0), thrust_low, thrust_high);
  out.thrust_limited = thrust != wrench(0);

  // 2. roll and pitch: p = G1^-1 [f, beta tau_x, beta tau_y, 0]
  const Eigen::Vector4d p_thrust = g1_inverse.col(0) * thrust;
  const Eigen::Vector4d p_roll_pitch = g1_inverse.col(1) * wrench(1) + g1_inverse.col(2) * wrench(2);
  out.roll_pitch_scale = max_roll_pitch_scale(p_thrust, p_roll_pitch);
  const Eigen::Vector4d p = p_thrust + out.roll_pitch_scale * p_roll_pitch;

  double lower = -INFINITY, upper = INFINITY;
  for (int i = 0; i < 4; ++i) {
    const Interval rotor = rotor_interval(p(i), s(i), squared_min, squared_max);
    lower = std::max(lower, rotor.lower);
    upper = std::min(upper, rotor.upper);
  }
  upper = std::max(upper, lower);  // an empty interval only by rounding after beta

  // 3. yaw along the null line
  const double lambda = solve_yaw(p, current_speeds, c, wrench(3), lower, upper);
  const Eigen::Vector4d squared = (p + lambda * s).cwiseMax(squared_min).cwiseMin(squared_max);
  out.rotor_speeds = squared.cwiseSqrt();
  out.wrench = model_.g1() * squared;
  // G2 (n - n_f) c / J_p: the reaction torque of the form solved (c = scale J_p / tau_m).
  if (c != 0) out.wrench += model_.g2() * (out.rotor_speeds - current_speeds) * (c / params.rotor_inertia);
  out.yaw_limited = std::abs(out.wrench(3) - wrench(3)) > 1e-9 * (1.0 + std::abs(wrench(3)));
  return out;
}

}  // namespace autotrans::indi
