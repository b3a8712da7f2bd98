#include "autotrans/planner/replan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "autotrans/planner/trajectory_optimizer.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The vehicle's bubbles with the optimiser's default cable sphere radius.
WholeBodyBubbles vehicle_bubbles(const vehicle::Vehicle& vehicle) {
  return WholeBodyBubbles(vehicle.cable_length, vehicle.payload_radius, vehicle.quad_radius,
                          TrajectoryCostParams{}.cable_bubble_radius);
}

// The first reason the result is not valid (see replan.hpp) and the terms a retry
// stiffens, or nullopt.
std::optional<Rejection> first_failure(const CheckReport& report, const CheckLimits& limits, bool moving_head,
                                       double clearance, double required) {
  if (clearance < required) {
    char line[160];
    if (clearance < 0.0) {
      std::snprintf(line, sizeof line, "a body comes %.3f m into a solid of the map", -clearance);
    } else {
      std::snprintf(line, sizeof line, "a body comes within %.3f m of a solid of the map (%.3f m required)",
                    clearance, required);
    }
    // The field's clearance is the collision term's business, with whatever the check broke.
    PenaltyTerms stiffen = report.valid ? PenaltyTerms::none() : violated_terms(report, limits);
    stiffen.collision = true;
    return Rejection{line, stiffen};
  }
  for (const std::string& failure : report.failures) {
    if (moving_head && failure.rfind("does not start at rest", 0) == 0) continue;
    return Rejection{failure, violated_terms(report, limits)};
  }
  return std::nullopt;
}

}  // namespace

BoundaryState state_at(const PayloadTrajectory& trajectory, double t) {
  BoundaryState state;
  for (int order = 0; order < 4; ++order) state.col(order) = trajectory.derivative(t, order);
  return state;
}

double hanging_clearance(const Esdf& esdf, const vehicle::Vehicle& vehicle, const Eigen::Vector3d& payload) {
  const DistanceFieldRef<Esdf> field(esdf);
  return vehicle_bubbles(vehicle).min_surface_clearance(field, payload, -Eigen::Vector3d::UnitZ());
}

double min_surface_clearance(const PayloadTrajectory& trajectory, const Esdf& esdf, const vehicle::Vehicle& vehicle,
                             double from_time, double step) {
  const double end = trajectory.duration();
  double worst = std::numeric_limits<double>::infinity();
  if (trajectory.empty() || from_time > end) return worst;
  const DistanceFieldRef<Esdf> field(esdf);
  const WholeBodyBubbles bubbles = vehicle_bubbles(vehicle);
  const double g = vehicle.gravity;
  for (double t = std::max(0.0, from_time);; t = std::min(end, t + step)) {
    const Eigen::Vector3d a = trajectory.derivative(t, 2);
    const Eigen::Vector3d rho =
        a.z() > -g ? cable_direction(a, g) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    worst = std::min(worst, bubbles.min_surface_clearance(field, trajectory.position(t), rho));
    if (t >= end) break;
  }
  return worst;
}

// The continuation's remainder after `from` as a MINCO seed: pieces about
// target_piece_duration long, points on the old trajectory, the head in place of its start.
OptimizationSeed continuation_seed(const ReplanRequest& request, const PlannerParams& params) {
  const PayloadTrajectory& old = *request.continuation;
  const double from = std::clamp(request.continuation_time, 0.0, old.duration());
  const double remaining = old.duration() - from;
  const int pieces = std::clamp(static_cast<int>(std::ceil(remaining / params.target_piece_duration)),
                                params.min_pieces, params.max_pieces);
  OptimizationSeed seed;
  seed.head = request.head;
  seed.tail.col(0) = request.goal;
  seed.points.resize(3, pieces - 1);
  for (int k = 1; k < pieces; ++k) seed.points.col(k - 1) = old.position(from + remaining * k / pieces);
  seed.durations = Eigen::VectorXd::Constant(pieces, std::max(remaining / pieces, params.shortest_piece_duration));
  return seed;
}

ReplanResult plan_from_state(const ReplanRequest& request, const scenario::World& world, const Esdf& esdf,
                             const vehicle::Vehicle& vehicle, const PlannerParams& params) {
  const Clock::time_point start = Clock::now();
  const scenario::Scenario& problem = world.scenario();
  ReplanResult result;
  TrajectoryFile& file = result.file;
  file.scenario = problem.name;
  file.backend = to_string(Backend::kLbfgs);
  file.yaw.value = request.yaw;
  file.vehicle = vehicle::planning_record(vehicle);
  const auto fail = [&](const std::string& reason) -> ReplanResult& {
    file.status = "failed";
    file.reason = reason;
    file.stats["time_ms.total"] = ms_since(start);
    return result;
  };
  if (!request.head.allFinite() || !request.goal.allFinite()) return fail("start or goal is not finite");
  if (!(std::isfinite(request.min_field_clearance) && request.min_field_clearance >= 0.0)) {
    return fail("min_field_clearance must be finite and >= 0");
  }

  PlannerSettings settings = planner_settings(params, vehicle, problem);
  const Eigen::Vector3d head_position = request.head.col(0);
  CheckLimits limits = CheckLimits::for_vehicle(vehicle, problem);
  limits.sample_step = params.check_sample_step;
  const bool moving_head = request.head.col(1).norm() > limits.start_tolerance ||
                           request.head.col(2).norm() > limits.start_tolerance;
  const ClearanceFieldRef<Esdf> field(esdf);
  int iterations = 0;

  // The backend with retries; a result must keep the whole body clear in the ESDF and pass
  // the independent check (see replan.hpp).
  const auto optimise = [&](const OptimizationSeed& seed, int retries) {
    RetryPolicy policy = params.retry;
    policy.count = retries;
    RetriedOptimization run = optimize_with_retries(
        settings.optimizer, field, seed, policy,
        [&](const OptimizationResult& optimum) {
          result.min_clearance = min_surface_clearance(optimum.trajectory, esdf, vehicle, 0.0);
          // The independent check, with the head position as the start.
          const CheckReport report = check_trajectory(world, optimum.trajectory, limits, head_position, request.goal);
          return first_failure(report, limits, moving_head, result.min_clearance, request.min_field_clearance);
        });
    iterations += run.iterations;
    return run;
  };
  const auto finish = [&](const RetriedOptimization& attempt, int pieces,
                          Clock::time_point backend_start) -> ReplanResult& {
    file.trajectory = attempt.result.trajectory;
    file.stats["time_ms.backend"] = ms_since(backend_start);
    file.stats["iterations"] = iterations;
    file.stats["cost"] = attempt.result.cost;
    file.stats["pieces"] = pieces;
    file.stats["retries"] = attempt.retries;
    if (attempt.failure) return fail("optimiser did not reach feasibility: " + *attempt.failure);
    file.status = "ok";
    file.stats["time_ms.total"] = ms_since(start);
    return result;
  };

  // The flown trajectory first, when it still ends at the goal (one retry at most).
  const PayloadTrajectory* old = request.continuation;
  if (old != nullptr && !old->empty() && request.continuation_time < old->duration() &&
      (old->position(old->duration()) - request.goal).norm() <= limits.goal_position_tolerance) {
    const Clock::time_point backend_start = Clock::now();
    const OptimizationSeed seed = continuation_seed(request, params);
    const RetriedOptimization attempt = optimise(seed, 1);
    if (!attempt.failure) {
      file.stats["seed"] = 1.0;
      file.stats["time_ms.frontend"] = 0.0;
      file.stats["expansions"] = 0.0;
      return finish(attempt, static_cast<int>(seed.durations.size()), backend_start);
    }
  }
  file.stats["seed"] = 0.0;

  // The search runs on the double integrator from (x_L, v_L); a head faster than its
  // speed limit (the optimiser's limit is the same fraction) is slowed for the seed only.
  const Clock::time_point search_start = Clock::now();
  Eigen::Vector3d search_velocity = request.head.col(1);
  const double speed = search_velocity.norm();
  if (speed > 0.99 * settings.search.v_max) search_velocity *= 0.99 * settings.search.v_max / speed;
  const SeedSearch seed_search =
      search_seed(params, settings.search, head_position, search_velocity, request.goal, DistanceFieldRef<Esdf>(esdf));
  const KinodynamicAstarResult& path = seed_search.search;
  file.stats["time_ms.frontend"] = ms_since(search_start);
  file.stats["expansions"] = path.expansions;
  if (!path.ok()) {
    return fail(std::string("no path from the current state: ") + to_string(path.status) + ": " + path.message);
  }
  const Clock::time_point backend_start = Clock::now();
  const MincoSeed resampled = minco_seed_for(params, settings.search, seed_search, DistanceFieldRef<Esdf>(esdf));
  OptimizationSeed seed;
  seed.head = request.head;
  seed.tail.col(0) = request.goal;
  seed.points = resampled.intermediate_points;
  seed.durations = resampled.durations;
  return finish(optimise(seed, params.retry.count), static_cast<int>(seed.durations.size()), backend_start);
}

}  // namespace autotrans::planner

namespace autotrans::planner {

std::optional<std::string> goal_rejection(const Eigen::Vector3d& goal, const scenario::Bounds& bounds,
                                          const Esdf& esdf, const vehicle::Vehicle& vehicle, double min_clearance) {
  char line[320];
  if (!goal.allFinite()) return std::string("goal rejected: a coordinate is not finite; send finite numbers");
  const double r = vehicle.payload_radius;
  if ((goal.array() - r < bounds.min.array()).any() || (goal.array() + r > bounds.max.array()).any()) {
    std::snprintf(line, sizeof line,
                  "goal rejected: (%.3f, %.3f, %.3f) is outside the bounds [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f] "
                  "(payload radius %.2f m included); pick a goal inside them",
                  goal.x(), goal.y(), goal.z(), bounds.min.x(), bounds.max.x(), bounds.min.y(), bounds.max.y(),
                  bounds.min.z(), bounds.max.z(), r);
    return std::string(line);
  }
  const double clearance = hanging_clearance(esdf, vehicle, goal);
  if (clearance < min_clearance) {
    std::snprintf(line, sizeof line,
                  "goal rejected: (%.3f, %.3f, %.3f) is inside an obstacle: the hanging payload, cable and quadrotor "
                  "there have %.3f m clearance, %.3f m needed; move the goal away from the obstacle",
                  goal.x(), goal.y(), goal.z(), clearance, min_clearance);
    return std::string(line);
  }
  return std::nullopt;
}

PayloadTrajectory braking_trajectory(const BoundaryState& head, double deceleration, double min_duration) {
  if (!(deceleration > 0.0) || !(min_duration > 0.0) || !head.allFinite()) {
    throw std::invalid_argument("braking_trajectory: deceleration and min_duration must be > 0, the head finite");
  }
  const Eigen::Vector3d velocity = head.col(1);
  const double duration = std::max(velocity.norm() / deceleration, min_duration);
  BoundaryState tail = BoundaryState::Zero();
  tail.col(0) = head.col(0) + 0.5 * duration * velocity;
  Minco minco;
  minco.set_conditions(head, tail, 1);
  minco.set_parameters(Eigen::Matrix3Xd(3, 0), Eigen::VectorXd::Constant(1, duration));
  return to_payload_trajectory(minco);
}

}  // namespace autotrans::planner
