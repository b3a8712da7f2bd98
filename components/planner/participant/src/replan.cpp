#include "autotrans/planner/replan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {
namespace {

using Clock = std::chrono::steady_clock;
using Vehicle = scenario::DefaultVehicle;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The default vehicle's bubbles with the optimiser's default cable sphere radius.
const WholeBodyBubbles& vehicle_bubbles() {
  static const WholeBodyBubbles bubbles(Vehicle::cable_length, Vehicle::payload_radius, Vehicle::quadrotor_radius,
                                        TrajectoryCostParams{}.cable_bubble_radius);
  return bubbles;
}

// The first reason the result is not valid (see replan.hpp), or nullopt.
std::optional<std::string> first_failure(const CheckReport& report, bool moving_head, double clearance) {
  if (clearance < 0.0) {
    char line[160];
    std::snprintf(line, sizeof line, "a body comes %.3f m into a solid of the map", -clearance);
    return std::string(line);
  }
  for (const std::string& failure : report.failures) {
    if (moving_head && failure.rfind("does not start at rest", 0) == 0) continue;
    return failure;
  }
  return std::nullopt;
}

}  // namespace

BoundaryState state_at(const PayloadTrajectory& trajectory, double t) {
  BoundaryState state;
  for (int order = 0; order < 4; ++order) state.col(order) = trajectory.derivative(t, order);
  return state;
}

double hanging_clearance(const Esdf& esdf, const Eigen::Vector3d& payload) {
  const DistanceFieldRef<Esdf> field(esdf);
  return vehicle_bubbles().min_surface_clearance(field, payload, -Eigen::Vector3d::UnitZ());
}

double min_surface_clearance(const PayloadTrajectory& trajectory, const Esdf& esdf, double from_time, double step) {
  const double end = trajectory.duration();
  double worst = std::numeric_limits<double>::infinity();
  if (trajectory.empty() || from_time > end) return worst;
  const DistanceFieldRef<Esdf> field(esdf);
  const WholeBodyBubbles& bubbles = vehicle_bubbles();
  for (double t = std::max(0.0, from_time);; t = std::min(end, t + step)) {
    const Eigen::Vector3d a = trajectory.derivative(t, 2);
    const Eigen::Vector3d rho =
        a.z() > -Vehicle::gravity ? cable_direction(a, Vehicle::gravity) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    worst = std::min(worst, bubbles.min_surface_clearance(field, trajectory.position(t), rho));
    if (t >= end) break;
  }
  return worst;
}

ReplanResult plan_from_state(const ReplanRequest& request, const scenario::World& world, const Esdf& esdf,
                             const PlannerParams& params) {
  const Clock::time_point start = Clock::now();
  const scenario::Scenario& problem = world.scenario();
  ReplanResult result;
  TrajectoryFile& file = result.file;
  file.scenario = problem.name;
  file.backend = to_string(Backend::kLbfgs);
  file.yaw.value = request.yaw;
  const auto fail = [&](const std::string& reason) -> ReplanResult& {
    file.status = "failed";
    file.reason = reason;
    file.stats["time_ms.total"] = ms_since(start);
    return result;
  };
  if (!request.head.allFinite() || !request.goal.allFinite()) return fail("start or goal is not finite");

  PlannerSettings settings = planner_settings(params, problem);
  // The search runs on the double integrator from (x_L, v_L); a head faster than its
  // speed limit (the optimiser's limit is the same fraction) is slowed for the seed only.
  const Eigen::Vector3d head_position = request.head.col(0);
  Eigen::Vector3d search_velocity = request.head.col(1);
  const double speed = search_velocity.norm();
  if (speed > 0.99 * settings.search.v_max) search_velocity *= 0.99 * settings.search.v_max / speed;
  const SeedSearch seed_search =
      search_seed(params, settings.search, head_position, search_velocity, request.goal, DistanceFieldRef<Esdf>(esdf));
  const KinodynamicAstarResult& path = seed_search.search;
  file.stats["time_ms.frontend"] = ms_since(start);
  file.stats["expansions"] = path.expansions;
  if (!path.ok()) return fail(std::string("no path from the current state: ") + to_string(path.status) + ": " + path.message);

  const Clock::time_point backend_start = Clock::now();
  const MincoSeed resampled = minco_seed_for(params, settings.search, seed_search, DistanceFieldRef<Esdf>(esdf));
  const int pieces = static_cast<int>(resampled.durations.size());
  OptimizationSeed seed;
  seed.head = request.head;
  seed.tail.col(0) = request.goal;
  seed.points = resampled.intermediate_points;
  seed.durations = resampled.durations;

  // The independent check sees the head position as the scenario start.
  scenario::Scenario check_problem = problem;
  check_problem.start.payload = head_position;
  check_problem.goal.payload = request.goal;
  const scenario::World check_world(check_problem);
  CheckLimits limits = CheckLimits::for_scenario(problem);
  limits.sample_step = params.check_sample_step;
  const bool moving_head = request.head.col(1).norm() > limits.start_tolerance ||
                           request.head.col(2).norm() > limits.start_tolerance;

  const ClearanceFieldRef<Esdf> field(esdf);
  TrajectoryCostParams& cost = settings.optimizer.cost;
  int iterations = 0, attempt = 0;
  OptimizationResult optimum;
  std::optional<std::string> failure;
  OptimizationSeed current = seed;
  for (;; ++attempt) {
    TrajectoryOptimizer optimizer(settings.optimizer, field);
    try {
      optimum = optimizer.optimize(current);
    } catch (const std::exception& error) {
      return fail(std::string("optimiser did not reach feasibility: ") + error.what());
    }
    iterations += optimum.iterations;
    result.min_clearance = min_surface_clearance(optimum.trajectory, esdf, 0.0);
    const CheckReport report = check_trajectory(check_world, optimum.trajectory, limits);
    failure = first_failure(report, moving_head, result.min_clearance);
    if (!failure || attempt >= params.retries) break;
    scale_penalties(cost, params.retry_weight_factor);
    cost.samples_per_piece *= 2;
    current = retry_start(seed, optimum, attempt + 1);
  }
  file.trajectory = optimum.trajectory;
  file.stats["time_ms.backend"] = ms_since(backend_start);
  file.stats["iterations"] = iterations;
  file.stats["cost"] = optimum.cost;
  file.stats["pieces"] = pieces;
  file.stats["retries"] = attempt;
  if (failure) return fail("optimiser did not reach feasibility: " + *failure);
  file.status = "ok";
  file.stats["time_ms.total"] = ms_since(start);
  return result;
}

}  // namespace autotrans::planner

namespace autotrans::planner {

std::optional<std::string> goal_rejection(const Eigen::Vector3d& goal, const scenario::Bounds& bounds,
                                          const Esdf& esdf, double min_clearance) {
  char line[320];
  if (!goal.allFinite()) return std::string("goal rejected: a coordinate is not finite; send finite numbers");
  const double r = Vehicle::payload_radius;
  if ((goal.array() - r < bounds.min.array()).any() || (goal.array() + r > bounds.max.array()).any()) {
    std::snprintf(line, sizeof line,
                  "goal rejected: (%.3f, %.3f, %.3f) is outside the bounds [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f] "
                  "(payload radius %.2f m included); pick a goal inside them",
                  goal.x(), goal.y(), goal.z(), bounds.min.x(), bounds.max.x(), bounds.min.y(), bounds.max.y(),
                  bounds.min.z(), bounds.max.z(), r);
    return std::string(line);
  }
  const double clearance = hanging_clearance(esdf, goal);
  if (clearance < min_clearance) {
    std::snprintf(line, sizeof line,
                  "goal rejected: (%.3f, %.3f, %.3f) is inside an obstacle: the hanging payload, cable and quadrotor "
                  "there have %.3f m clearance, %.3f m needed; move the goal away from the obstacle",
                  goal.x(), goal.y(), goal.z(), clearance, min_clearance);
    return std::string(line);
  }
  return std::nullopt;
}

}  // namespace autotrans::planner
