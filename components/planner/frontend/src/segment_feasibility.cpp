// Feasibility of one cubic segment (motion primitive or analytic shot): dynamic limits,
// search bounds and whole-body clearance. See kinodynamic_astar.hpp for the argument.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "autotrans/planner/kinodynamic_astar.hpp"

namespace autotrans::planner {
namespace {

constexpr double kRelativeTolerance = 1e-9;

/// Maximum of |v(t)|^2 over [0, T] for v(t) = v0 + 2 c2 t + 3 c3 t^2: the end points and the
/// real roots in (0, T) of d|v|^2/dt / 2 = v.a = k0 + k1 t + k2 t^2 + k3 t^3 with
///   k0 = 2 v0.c2,  k1 = 6 v0.c3 + 4 |c2|^2,  k2 = 18 c2.c3,  k3 = 18 |c3|^2.
double max_squared_speed(const CubicSegment& segment) {
  const double T = segment.duration;
  const Eigen::Vector3d& v0 = segment.start_velocity;
  const Eigen::Vector3d& c2 = segment.c2;
  const Eigen::Vector3d& c3 = segment.c3;
  const double k0 = 2.0 * v0.dot(c2);
  const double k1 = 6.0 * v0.dot(c3) + 4.0 * c2.squaredNorm();
  const double k2 = 18.0 * c2.dot(c3);
  const double k3 = 18.0 * c3.squaredNorm();
  double best = std::max(v0.squaredNorm(), segment.velocity(T).squaredNorm());
  const auto consider = [&](double t) {
    if (t > 0.0 && t < T) best = std::max(best, segment.velocity(t).squaredNorm());
  };
  const double scale = std::max({std::abs(k0), std::abs(k1), std::abs(k2), std::abs(k3)});
  const double negligible = 1e-12 * scale;
  if (scale == 0.0) return best;
  if (k3 > negligible) {
    Eigen::Matrix3d companion = Eigen::Matrix3d::Zero();  // of t^3 + (k2 t^2 + k1 t + k0)/k3
    companion(1, 0) = 1.0;
    companion(2, 1) = 1.0;
    companion(0, 2) = -k0 / k3;
    companion(1, 2) = -k1 / k3;
    companion(2, 2) = -k2 / k3;
    const Eigen::EigenSolver<Eigen::Matrix3d> solver(companion, false);
    for (int i = 0; i < 3; ++i) {
      const auto root = solver.eigenvalues()(i);
      if (std::abs(root.imag()) <= 1e-9 * std::max(1.0, std::abs(root.real()))) consider(root.real());
    }
  } else if (std::abs(k2) > negligible) {
    const double discriminant = k1 * k1 - 4.0 * k2 * k0;
    if (discriminant >= 0.0) {
      const double root = std::sqrt(discriminant);
      consider((-k1 + root) / (2.0 * k2));
      consider((-k1 - root) / (2.0 * k2));
    }
  } else if (std::abs(k1) > negligible) {
    consider(-k0 / k1);
  }
  return best;
}

}  // namespace

bool KinodynamicAstar::payload_stays_in_bounds(const CubicSegment& segment) const {
  // Per axis the payload coordinate is a cubic; its extremes are at the ends or where the
  // velocity component 3 c3 t^2 + 2 c2 t + v0 vanishes.
  const double T = segment.duration;
  if (!in_bounds(segment.position(0.0)) || !in_bounds(segment.position(T))) return false;
  for (int axis = 0; axis < 3; ++axis) {
    const double qa = 3.0 * segment.c3(axis), qb = 2.0 * segment.c2(axis);
    const double qc = segment.start_velocity(axis);
    double roots[2];
    int count = 0;
    if (qa != 0.0) {
      const double discriminant = qb * qb - 4.0 * qa * qc;
      if (discriminant >= 0.0) {
        roots[count++] = (-qb + std::sqrt(discriminant)) / (2.0 * qa);
        roots[count++] = (-qb - std::sqrt(discriminant)) / (2.0 * qa);
      }
    } else if (qb != 0.0) {
      roots[count++] = -qc / qb;
    }
    for (int i = 0; i < count; ++i) {
      if (roots[i] > 0.0 && roots[i] < T && !in_bounds(segment.position(roots[i]))) return false;
    }
  }
  return true;
}

double KinodynamicAstar::max_speed(const CubicSegment& segment) const {
  return std::sqrt(max_squared_speed(segment));
}

bool KinodynamicAstar::segment_is_feasible(const CubicSegment& segment,
                                           const DistanceField& field) const {
  return check_segment(segment, field) == SegmentCheck::kFeasible;
}

KinodynamicAstar::SegmentCheck KinodynamicAstar::check_segment(const CubicSegment& segment,
                                                               const DistanceField& field) const {
  const KinodynamicAstarParams& p = params_;
  const double T = segment.duration;
  // The acceleration is linear in t: its norm (convex) and its z (linear) peak at the ends.
  const Eigen::Vector3d a_start = segment.acceleration(0.0);
  const Eigen::Vector3d a_end = segment.acceleration(T);
  const double a_limit = p.a_max * (1.0 + kRelativeTolerance);
  const double z_floor = -p.gravity + p.tension_epsilon - kRelativeTolerance;
  if (a_start.norm() > a_limit || a_end.norm() > a_limit) return SegmentCheck::kLimitViolated;
  if (a_start.z() < z_floor || a_end.z() < z_floor) return SegmentCheck::kLimitViolated;
  const double speed = max_speed(segment);
  if (speed > p.v_max * (1.0 + kRelativeTolerance)) return SegmentCheck::kLimitViolated;

  // Body-point speed bound: |x_L'| + l |rho'|, |rho'| <= |jerk| / |a + g e_z|, and
  // |a + g e_z| is smallest at t* = clamp(-w0.j / |j|^2, 0, T) (w linear in t).
  const Eigen::Vector3d jerk = segment.jerk();
  Eigen::Vector3d w0 = a_start;
  w0.z() += p.gravity;
  double w_min = w0.norm();
  const double jerk2 = jerk.squaredNorm();
  if (jerk2 > 0.0) {
    const double t_closest = std::clamp(-w0.dot(jerk) / jerk2, 0.0, T);
    w_min = (w0 + t_closest * jerk).norm();
  }
  const double body_speed = speed + p.cable_length * std::sqrt(jerk2) / w_min;
  if (!payload_stays_in_bounds(segment)) return SegmentCheck::kOutOfBounds;

  // Per bubble, march in time with steps of max(check_spacing, clearance excess) of body
  // motion (sphere tracing), always ending exactly at T. On a 1-Lipschitz field a step of
  // the excess cannot reach the margin; a step of check_spacing between two checked points
  // can lose at most check_spacing / 2 of clearance in between. An Esdf is not 1-Lipschitz
  // (the step is not divided by Esdf::kLipschitzBound): kinodynamic_astar.hpp states what
  // holds then.
  for (const WholeBodyBubbles::Bubble& bubble : bubbles_.bubbles()) {
    const double required = bubble.radius + p.safety_margin;
    double t = 0.0;
    while (true) {
      const Eigen::Vector3d rho = cable_direction(segment.acceleration(t), p.gravity);
      const double excess =
          field.distance(WholeBodyBubbles::centre(bubble, segment.position(t), rho)) - required;
      if (!(excess >= 0.0)) return SegmentCheck::kCollision;
      if (t >= T) break;
      t = body_speed > 0.0 ? std::min(T, t + std::max(p.check_spacing, excess) / body_speed) : T;
    }
  }
  return SegmentCheck::kFeasible;
}

bool KinodynamicAstar::joint_is_clear(const Eigen::Vector3d& payload_position,
                                      const Eigen::Vector3d& input_before,
                                      const Eigen::Vector3d& input_after,
                                      const DistanceField& field) const {
  // The cable swings from rho_a to rho_b about the fixed payload along the great circle
  //   rho(s) = (sin((1 - s) W) rho_a + sin(s W) rho_b) / sin W,   W = angle(rho_a, rho_b),
  // (W < pi: both directions point below the horizon, the cable being taut). A bubble at
  // distance d from the payload moves d dW per angle step dW, so per bubble the angle
  // advances by max(check_spacing, clearance excess) / d (sphere tracing, as for segments).
  // Both end directions are checked by the adjacent segments.
  if (input_before == input_after) return true;
  const KinodynamicAstarParams& p = params_;
  const Eigen::Vector3d rho_a = cable_direction(input_before, p.gravity);
  const Eigen::Vector3d rho_b = cable_direction(input_after, p.gravity);
  const double angle = std::acos(std::clamp(rho_a.dot(rho_b), -1.0, 1.0));
  if (angle * bubbles_.cable_length() <= p.check_spacing) return true;
  const double sin_angle = std::sin(angle);
  for (const WholeBodyBubbles::Bubble& bubble : bubbles_.bubbles()) {
    if (bubble.distance_from_payload <= 0.0) continue;  // the payload sphere does not move
    const double required = bubble.radius + p.safety_margin;
    double swept = 0.0;
    while (true) {
      const Eigen::Vector3d rho =
          (std::sin(angle - swept) * rho_a + std::sin(swept) * rho_b) / sin_angle;
      const double excess =
          field.distance(WholeBodyBubbles::centre(bubble, payload_position, rho)) - required;
      if (!(excess >= 0.0)) return false;
      if (swept >= angle) break;
      swept = std::min(angle, swept + std::max(p.check_spacing, excess) / bubble.distance_from_payload);
    }
  }
  return true;
}

}  // namespace autotrans::planner
