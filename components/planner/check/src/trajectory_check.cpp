#include "autotrans/planner/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace autotrans::planner {

namespace {

using Eigen::Vector3d;

// Payload position, velocity and acceleration at increasing times, read straight from
// the trajectory's polynomials (one Horner pass gives all three) by a cursor that walks
// the pieces forward instead of searching for each time. The piece of t is the last one
// starting at or before t, as PayloadTrajectory::locate; before 0 the first piece and
// after the end the last one are continued (PayloadTrajectory::derivative_extended),
// which the finite differences at the ends need.
class PieceCursor {
 public:
  explicit PieceCursor(const PayloadTrajectory& trajectory) : pieces_(trajectory.pieces()) {
    starts_.reserve(pieces_.size());
    double start = 0.0;
    for (const PolynomialPiece& piece : pieces_) {
      starts_.push_back(start);
      start += piece.duration;
    }
  }

  // Times must not decrease between calls (a cursor only moves forward).
  void at(double t, Vector3d& position, Vector3d& velocity, Vector3d& acceleration) {
    while (index_ + 1 < pieces_.size() && starts_[index_ + 1] <= t) ++index_;
    const double tau = t - starts_[index_];
    const Eigen::Matrix<double, 3, Eigen::Dynamic>& c = pieces_[index_].coefficients;
    // Horner with derivatives: after the loop p = P(tau), v = P'(tau), a = P''(tau) / 2.
    Vector3d p = Vector3d::Zero(), v = Vector3d::Zero(), a = Vector3d::Zero();
    for (Eigen::Index j = c.cols() - 1; j >= 0; --j) {
      a = a * tau + v;
      v = v * tau + p;
      p = p * tau + c.col(j);
    }
    position = p;
    velocity = v;
    acceleration = 2.0 * a;
  }

 private:
  const std::vector<PolynomialPiece>& pieces_;
  std::vector<double> starts_;
  std::size_t index_ = 0;
};

// Keeps the worst value of one kind of failure and when it first happened.
struct Tracker {
  const char* what;
  const char* unit;
  double limit;
  bool failed = false;
  double first_time = 0, worst = 0;

  void violated(double t, double value, bool worse) {
    if (!failed) {
      failed = true;
      first_time = t;
      worst = value;
    } else if (worse) {
      worst = value;
    }
  }
  void report(std::vector<std::string>& failures) const {
    if (!failed) return;
    char line[256];
    std::snprintf(line, sizeof line, "%s: first at t = %.3f s, worst %.4g %s (limit %.4g %s)", what, first_time,
                  worst, unit, limit, unit);
    failures.emplace_back(line);
  }
};

}  // namespace

CheckLimits::CheckLimits(const vehicle::Vehicle& vehicle)
    : quadrotor_mass(vehicle.quad_mass),
      payload_mass(vehicle.payload_mass),
      cable_length(vehicle.cable_length),
      gravity(vehicle.gravity),
      quadrotor_radius(vehicle.quad_radius),
      payload_radius(vehicle.payload_radius),
      thrust_min(vehicle.thrust_min),
      thrust_max(vehicle.thrust_max),
      tilt_max_deg(vehicle.tilt_max_deg),
      v_max(vehicle.v_max),
      a_max(vehicle.a_max),
      taut_margin(vehicle.taut_margin) {}

CheckLimits CheckLimits::for_vehicle(const vehicle::Vehicle& vehicle, const scenario::Scenario& scenario) {
  CheckLimits limits(vehicle);
  limits.v_max = scenario.limits.v_max_or(limits.v_max);
  limits.a_max = scenario.limits.a_max_or(limits.a_max);
  return limits;
}

void CheckLimits::validate() const {
  const auto positive = [](double value, const char* field) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument(std::string("CheckLimits.") + field + " must be positive and finite");
    }
  };
  positive(quadrotor_mass, "quadrotor_mass");
  positive(payload_mass, "payload_mass");
  positive(cable_length, "cable_length");
  positive(gravity, "gravity");
  positive(quadrotor_radius, "quadrotor_radius");
  positive(payload_radius, "payload_radius");
  positive(thrust_min, "thrust_min");
  positive(thrust_max, "thrust_max");
  positive(tilt_max_deg, "tilt_max_deg");
  positive(v_max, "v_max");
  positive(a_max, "a_max");
  positive(taut_margin, "taut_margin");
  positive(sample_step, "sample_step");
  positive(start_tolerance, "start_tolerance");
  positive(goal_position_tolerance, "goal_position_tolerance");
  positive(goal_speed_tolerance, "goal_speed_tolerance");
  positive(goal_acceleration_tolerance, "goal_acceleration_tolerance");
  if (!(thrust_min < thrust_max)) throw std::invalid_argument("CheckLimits.thrust_min must be below thrust_max");
  if (!(tolerance >= 0.0 && tolerance < 1.0)) throw std::invalid_argument("CheckLimits.tolerance must be in [0, 1)");
}

CheckReport check_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory,
                             const CheckLimits& limits) {
  return check_trajectory(world, trajectory, limits, world.scenario().start.payload, world.scenario().goal.payload);
}

CheckReport check_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory,
                             const CheckLimits& limits, const Eigen::Vector3d& start_payload,
                             const Eigen::Vector3d& goal_payload) {
  limits.validate();
  CheckReport report;
  if (trajectory.empty()) {
    report.failures.emplace_back("the trajectory has no pieces");
    return report;
  }
  const double g = limits.gravity, l = limits.cable_length, slack = 1.0 + limits.tolerance;
  const Vector3d up = Vector3d::UnitZ();

  // 1. Start at rest at start.payload, end at rest near goal.payload.
  const double duration = trajectory.duration();
  const double start_error = (trajectory.position(0.0) - start_payload).norm();
  const double start_speed = trajectory.derivative(0.0, 1).norm();
  const double start_acceleration = trajectory.derivative(0.0, 2).norm();
  char line[256];
  if (start_error > limits.start_tolerance || start_speed > limits.start_tolerance ||
      start_acceleration > limits.start_tolerance) {
    std::snprintf(line, sizeof line, "does not start at rest at start.payload: %.4g m away, %.4g m/s, %.4g m/s^2",
                  start_error, start_speed, start_acceleration);
    report.failures.emplace_back(line);
  }
  const double goal_error = (trajectory.position(duration) - goal_payload).norm();
  const double goal_speed = trajectory.derivative(duration, 1).norm();
  const double goal_acceleration = trajectory.derivative(duration, 2).norm();
  if (goal_error > limits.goal_position_tolerance || goal_speed > limits.goal_speed_tolerance ||
      goal_acceleration > limits.goal_acceleration_tolerance) {
    std::snprintf(line, sizeof line, "does not end at rest at goal.payload: %.4g m away, %.4g m/s, %.4g m/s^2",
                  goal_error, goal_speed, goal_acceleration);
    report.failures.emplace_back(line);
  }

  // 2 and 3, sampled.
  Tracker payload_contact{"payload sphere touches a solid", "m clearance", 0.0};
  Tracker cable_contact{"cable touches a solid", "m clearance", 0.0};
  Tracker quadrotor_contact{"quadrotor sphere touches a solid", "m clearance", 0.0};
  Tracker thrust_low{"thrust below its minimum", "N", limits.thrust_min};
  Tracker thrust_high{"thrust above its maximum", "N", limits.thrust_max};
  Tracker tilt{"tilt above its maximum", "deg", limits.tilt_max_deg};
  Tracker speed{"payload speed above v_max", "m/s", limits.v_max};
  Tracker acceleration{"payload acceleration above a_max", "m/s^2", limits.a_max};
  Tracker taut{"cable not taut (payload falls too fast)", "m/s^2 a_L.z", -g + limits.taut_margin};

  // x_Q = x_L - l rho(a_L) = x_L + l (a_L + g e_z) / |a_L + g e_z|.
  const auto quadrotor_from = [&](const Vector3d& payload, const Vector3d& payload_acceleration) -> Vector3d {
    const Vector3d lift = payload_acceleration + g * up;
    return payload + l * lift / lift.norm();
  };
  // The quadrotor's velocity and acceleration are central differences of its sampled
  // position with step h = sample_step / 2: sample t_k = k sample_step has neighbours
  // (2k -/+ 1) h, so the point ahead of one sample is the point behind the next and each
  // is computed once. Truncation error h^2/12 |x_Q''''| stays below 1e-4 m/s^2 for
  // |x_Q''''| up to 1e3 m/s^4 at the planner's 2 ms step; rounding error eps |x| / h^2
  // is about 1e-8 m/s^2 at 1 ms. The last sample (t = duration) has its own neighbours.
  const double h = 0.5 * limits.sample_step;
  PieceCursor at_sample(trajectory), at_midpoint(trajectory);
  const auto quadrotor_at_time = [&](PieceCursor& cursor, double t) -> Vector3d {
    Vector3d position, unused_velocity, lift_acceleration;
    cursor.at(t, position, unused_velocity, lift_acceleration);
    return quadrotor_from(position, lift_acceleration);
  };
  Vector3d quadrotor_behind = quadrotor_at_time(at_midpoint, -h);

  constexpr double kInf = std::numeric_limits<double>::infinity();
  report.min_clearance_payload = report.min_clearance_cable = report.min_clearance_quadrotor = kInf;
  report.min_thrust = kInf;
  report.max_thrust = report.max_speed = report.max_acceleration = 0.0;
  report.min_vertical_acceleration = kInf;
  // Tilt is compared as its cosine (acos is decreasing), so acos runs only for failures
  // and the extreme.
  const double min_cos_tilt = std::cos(std::min(limits.tilt_max_deg * slack, 180.0) * std::numbers::pi / 180.0);
  double smallest_cos_tilt = kInf;
  const int steps = static_cast<int>(std::ceil(duration / limits.sample_step));
  std::vector<double> times(static_cast<size_t>(steps) + 1);
  std::vector<Vector3d> payload_at(times.size()), quadrotor_at(times.size());
  double quadrotor_speed_max = 0.0, quadrotor_acceleration_max = 0.0;
  // Dynamic limits at every sample.
  for (int k = 0; k <= steps; ++k) {
    const bool last = k == steps;
    const double t = last ? duration : k * limits.sample_step;
    Vector3d payload, velocity, payload_acceleration;
    at_sample.at(t, payload, velocity, payload_acceleration);
    const Vector3d quadrotor = quadrotor_from(payload, payload_acceleration);
    if (last) {  // duration - h may lie before the midpoint cursor: a fresh one
      PieceCursor at_end(trajectory);
      quadrotor_behind = quadrotor_at_time(at_end, duration - h);
    }
    const Vector3d quadrotor_ahead = quadrotor_at_time(at_midpoint, last ? duration + h : (2 * k + 1) * h);
    const Vector3d quadrotor_acceleration = (quadrotor_ahead - 2.0 * quadrotor + quadrotor_behind) / (h * h);
    quadrotor_speed_max = std::max(quadrotor_speed_max, ((quadrotor_ahead - quadrotor_behind) / (2.0 * h)).norm());
    quadrotor_acceleration_max = std::max(quadrotor_acceleration_max, quadrotor_acceleration.norm());
    quadrotor_behind = quadrotor_ahead;
    times[static_cast<size_t>(k)] = t;
    payload_at[static_cast<size_t>(k)] = payload;
    quadrotor_at[static_cast<size_t>(k)] = quadrotor;

    const Vector3d thrust = limits.quadrotor_mass * (quadrotor_acceleration + g * up) +
                            limits.payload_mass * (payload_acceleration + g * up);
    const double thrust_norm = thrust.norm();
    const double cos_tilt = std::clamp(thrust.z() / thrust_norm, -1.0, 1.0);
    const double speed_now = velocity.norm(), acceleration_now = payload_acceleration.norm();

    if (thrust_norm < limits.thrust_min / slack) thrust_low.violated(t, thrust_norm, thrust_norm < report.min_thrust);
    if (thrust_norm > limits.thrust_max * slack) thrust_high.violated(t, thrust_norm, thrust_norm > report.max_thrust);
    if (cos_tilt < min_cos_tilt) {
      tilt.violated(t, std::acos(cos_tilt) * 180.0 / std::numbers::pi, cos_tilt < smallest_cos_tilt);
    }
    if (speed_now > limits.v_max * slack) speed.violated(t, speed_now, speed_now > report.max_speed);
    if (acceleration_now > limits.a_max * slack) {
      acceleration.violated(t, acceleration_now, acceleration_now > report.max_acceleration);
    }
    if (payload_acceleration.z() + g < limits.taut_margin / slack) {
      taut.violated(t, payload_acceleration.z(), payload_acceleration.z() < report.min_vertical_acceleration);
    }

    report.min_thrust = std::min(report.min_thrust, thrust_norm);
    report.max_thrust = std::max(report.max_thrust, thrust_norm);
    smallest_cos_tilt = std::min(smallest_cos_tilt, cos_tilt);
    report.max_speed = std::max(report.max_speed, speed_now);
    report.max_acceleration = std::max(report.max_acceleration, acceleration_now);
    report.min_vertical_acceleration = std::min(report.min_vertical_acceleration, payload_acceleration.z());
    ++report.samples;
  }
  report.max_tilt_deg = std::acos(smallest_cos_tilt) * 180.0 / std::numbers::pi;

  // Clearance of each body at the samples. Distance to the solids is 1-Lipschitz, and so
  // is the cable's clearance in the larger displacement of its two ends (no point of the
  // segment moves further). So once a sample shows clearance c, a later sample whose body
  // has moved less than c - floor from it is provably above floor and is not queried,
  // where floor = max(0, the smallest clearance at samples 0.1 s apart) >= the smallest
  // clearance of all samples when that is positive. (Sparser floor samples save more
  // queries than their looser floor costs: 0.1 s apart instead of every tenth sample
  // makes 2.5x fewer queries on the planning benchmark's trajectories.) Every sample at
  // or below floor, hence every contact and the smallest clearance, is still found
  // exactly; with skip_far_samples off every sample is queried (what the tests compare
  // against).
  const size_t coarse_stride = std::max<size_t>(1, static_cast<size_t>(std::lround(0.1 / limits.sample_step)));
  std::vector<double> coarse;  // the floor samples' clearances, reused by the main pass
  const auto clearances = [&](Tracker& contact, double& min_clearance, auto&& displacement, auto&& clearance) {
    double floor = 0.0;
    coarse.clear();
    if (limits.skip_far_samples) {
      for (size_t k = 0; k < times.size(); k += coarse_stride) coarse.push_back(clearance(k));
      report.clearance_queries += static_cast<int>(coarse.size());
      floor = std::max(0.0, *std::min_element(coarse.begin(), coarse.end()));
    }
    size_t anchor = 0;     // the last queried sample
    double reach = -kInf;  // its clearance minus floor (no skipping unless > 0)
    for (size_t k = 0; k < times.size(); ++k) {
      if (reach > 0.0 && displacement(k, anchor) < reach) continue;
      const bool known = !coarse.empty() && k % coarse_stride == 0;
      const double c = known ? coarse[k / coarse_stride] : clearance(k);
      report.clearance_queries += known ? 0 : 1;
      if (c < 0.0) contact.violated(times[k], c, c < min_clearance);
      min_clearance = std::min(min_clearance, c);
      reach = limits.skip_far_samples ? c - floor : -kInf;
      anchor = k;
    }
  };
  const auto moved = [](const std::vector<Vector3d>& at) {
    return [&at](size_t k, size_t anchor) { return (at[k] - at[anchor]).norm(); };
  };
  clearances(payload_contact, report.min_clearance_payload, moved(payload_at),
             [&](size_t k) { return world.signed_distance(payload_at[k]) - limits.payload_radius; });
  clearances(cable_contact, report.min_clearance_cable,
             [&](size_t k, size_t anchor) {
               return std::max((payload_at[k] - payload_at[anchor]).norm(),
                               (quadrotor_at[k] - quadrotor_at[anchor]).norm());
             },
             [&](size_t k) { return world.segment_clearance(quadrotor_at[k], payload_at[k]); });
  clearances(quadrotor_contact, report.min_clearance_quadrotor, moved(quadrotor_at),
             [&](size_t k) { return world.signed_distance(quadrotor_at[k]) - limits.quadrotor_radius; });
  for (const Tracker* tracker : {&payload_contact, &cable_contact, &quadrotor_contact, &thrust_low, &thrust_high,
                                 &tilt, &speed, &acceleration, &taut}) {
    tracker->report(report.failures);
  }
  report.valid = report.failures.empty();
  return report;
}

}  // namespace autotrans::planner
