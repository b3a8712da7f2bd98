#include "autotrans/planner/planner.hpp"

#include "autotrans/planner/ipopt_backend.hpp"
#include "autotrans/planner/passage_condition.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace autotrans::planner {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The first body of the system hanging at rest at `payload` (cable straight down) that
// touches a solid of the exact world, in words; nullopt when all are clear.
std::optional<std::string> hanging_contact(const scenario::World& world, const vehicle::Vehicle& vehicle,
                                           const Eigen::Vector3d& payload) {
  const Eigen::Vector3d quadrotor = payload + vehicle.cable_length * Eigen::Vector3d::UnitZ();
  const auto describe = [](const char* body, const scenario::Contact& contact) {
    char line[256];
    std::snprintf(line, sizeof line, "the %s touches %s (%.3f m deep)", body,
                  contact.obstacle.c_str(), contact.depth);
    return std::string(line);
  };
  if (auto contact = world.sphere_contact(payload, vehicle.payload_radius)) {
    return describe("payload sphere", *contact);
  }
  if (auto contact = world.segment_contact(payload, quadrotor)) return describe("cable", *contact);
  if (auto contact = world.sphere_contact(quadrotor, vehicle.quad_radius)) {
    return describe("quadrotor sphere", *contact);
  }
  return std::nullopt;
}

// The offline-checking backend: the same seed, limits, bubbles and energy + time
// cost as the real-time one, with the limits as explicit constraints at the sample
// points (Ipopt). Fills the trajectory, check and stats; returns why it failed.
std::optional<std::string> solve_offline(const scenario::World& world, const Esdf& esdf, const IpoptOptions& options,
                                         int samples_per_piece, const OptimizationSeed& seed, const TrajectoryCostParams& cost,
                                         const CheckLimits& check_limits, PlanOutcome& outcome) {
  const double energy_weight = std::max(cost.energy_weight, 1e-12);
  const IpoptResult result = solve_with_ipopt(ipopt_problem(seed, cost, samples_per_piece, esdf), options);

  Minco minco;
  minco.set_conditions(seed.head, seed.tail, static_cast<int>(result.durations.size()));
  minco.set_parameters(result.points, result.durations);
  TrajectoryFile& file = outcome.file;
  file.trajectory = to_payload_trajectory(minco);
  const Clock::time_point check_start = Clock::now();
  outcome.check = check_trajectory(world, file.trajectory, check_limits);
  file.stats["time_ms.check"] = milliseconds_since(check_start);
  file.stats["iterations"] = result.iterations;
  file.stats["cost"] = result.cost * energy_weight;
  file.stats["objective"] = result.cost * energy_weight;
  file.stats["max_violation"] = result.max_violation;
  // An iterate Ipopt stopped at by its iteration or time cap is still a feasible
  // point of the same problem (an upper bound on its local optimum) when it meets
  // every constraint; it is reported as such (stats converged = 0), not hidden.
  const bool capped = result.status == "Maximum_Iterations_Exceeded" || result.status == "Maximum_CpuTime_Exceeded";
  file.stats["converged"] = result.success ? 1.0 : 0.0;
  if (!result.success && !(capped && result.max_violation <= 1e-6)) return "ipopt did not converge: " + result.status;
  if (!outcome.check.valid) {
    return "ipopt solution fails the check: " +
           (outcome.check.failures.empty() ? std::string("check failed") : outcome.check.failures.front());
  }
  return std::nullopt;
}

}  // namespace

IpoptProblem ipopt_problem(const OptimizationSeed& seed, const TrajectoryCostParams& cost, int samples_per_piece,
                           const Esdf& esdf) {
  IpoptProblem problem;
  problem.head = seed.head;
  problem.tail = seed.tail;
  problem.initial_points = seed.points;
  problem.initial_durations = seed.durations;
  problem.system = cost.system;
  problem.limits = cost.limits;
  const WholeBodyBubbles bubbles(cost.system.cable_length, cost.payload_radius, cost.quadrotor_radius,
                                 cost.cable_bubble_radius);
  for (const WholeBodyBubbles::Bubble& bubble : bubbles.bubbles()) {
    problem.bubbles.push_back({bubble.distance_from_payload / cost.system.cable_length, bubble.radius});
  }
  problem.safety_margin = cost.safety_margin;
  // Ipopt minimises energy + time_weight T; ours is energy_weight energy + time_weight T.
  problem.time_weight = cost.time_weight / std::max(cost.energy_weight, 1e-12);
  problem.samples_per_piece = samples_per_piece > 0 ? samples_per_piece : cost.samples_per_piece;
  problem.esdf = &esdf;
  return problem;
}

const char* to_string(Backend backend) {
  return backend == Backend::kIpopt ? "ipopt" : "lbfgs";
}

std::vector<GuidePoint> hanging_guide_body(const KinodynamicAstarParams& search) {
  // Payload, cable midpoint and quadrotor: every cable point is within l / 4 of the
  // midpoint or inside an end sphere's reach, so the midpoint needs l / 4 (a guide may be
  // conservative; each point costs a field query per cell).
  const double l = search.cable_length, margin = search.safety_margin;
  return {{0.0, search.payload_radius + margin}, {0.5 * l, 0.25 * l + margin}, {l, search.quadrotor_radius + margin}};
}

namespace {

// Largest whole-search-box guide grid (cells): about 0.2 s at the 107 ns per cell that both
// guides together took on gap-1-0 (hanging body, then payload only).
constexpr double kWholeBoxGuideCells = 2.0e6;

// The fallback search's guide. It follows the hanging system where that reaches the start
// (a payload-only guide leads under shelves the quadrotor cannot pass), else cells that fit
// the quadrotor sphere (a slot only a swung cable passes); over the start-goal box grown
// by guide.margin, and over the whole search box when neither reaches the start there (a
// door further off the straight line than the margin).
void build_seed_guide(GeodesicGuide& guide, const PlannerParams& params, const KinodynamicAstarParams& search,
                      const Eigen::Vector3d& start, const Eigen::Vector3d& goal, const DistanceField& field) {
  GeodesicGuideParams guide_params = params.guide;
  guide_params.min_clearance = std::max(search.payload_radius, search.quadrotor_radius) + search.safety_margin;
  guide_params.body = hanging_guide_body(search);
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(guide_params.margin);
  Eigen::Vector3d lo = (start.cwiseMin(goal) - grow).cwiseMax(search.bounds_min);
  Eigen::Vector3d hi = (start.cwiseMax(goal) + grow).cwiseMin(search.bounds_max);
  for (;;) {
    guide.build(field, lo, hi, goal, guide_params);
    if (std::isfinite(guide.distance(start))) return;
    guide.use_single_point(guide_params.min_clearance);
    if (std::isfinite(guide.distance(start))) return;
    if (lo == search.bounds_min && hi == search.bounds_max) return;
    const Eigen::Vector3d cells = ((search.bounds_max - search.bounds_min) / guide_params.resolution).array().floor() + 1.0;
    if (cells.prod() > kWholeBoxGuideCells) return;  // a building-sized box: keep the local guide
    lo = search.bounds_min;
    hi = search.bounds_max;
  }
}

}  // namespace

SeedSearch search_seed(const PlannerParams& params, const KinodynamicAstarParams& search,
                       const Eigen::Vector3d& start_position, const Eigen::Vector3d& start_velocity,
                       const Eigen::Vector3d& goal, const DistanceField& field) {
  const Clock::time_point deadline =
      params.search_time_budget_ms > 0.0
          ? Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double, std::milli>(params.search_time_budget_ms))
          : Clock::time_point::max();
  // Every stage shares the one deadline; the message then says so with the time.
  const auto timed = [&](KinodynamicAstar astar, const GeodesicGuide* guide) {
    astar.set_deadline(deadline);
    astar.set_guide(guide);
    KinodynamicAstarResult found = astar.search(start_position, start_velocity, goal, field);
    if (found.status == SearchStatus::kNoPathFound && Clock::now() > deadline) {
      char line[160];
      std::snprintf(line, sizeof line, "no path found within the %.0f ms budget (%d expansions in this stage)",
                    params.search_time_budget_ms, found.expansions);
      found.message = line;
    }
    return found;
  };
  KinodynamicAstarParams coarse = search;
  if (params.fallback_input_samples_per_axis > 0) {
    coarse.max_expansions = std::min(search.max_expansions, params.fallback_after_expansions);
  }
  SeedSearch seed{timed(KinodynamicAstar(coarse), nullptr), false};
  if (seed.search.status != SearchStatus::kNoPathFound || params.fallback_input_samples_per_axis <= 0 ||
      Clock::now() > deadline) {
    return seed;
  }
  // A finer input grid reaches manoeuvres (strong cable lean) the coarse one cannot.
  KinodynamicAstarParams fine = search;
  fine.input_samples_per_axis = params.fallback_input_samples_per_axis;
  fine.lean_input_azimuths = params.fallback_lean_azimuths;
  int expansions = seed.search.expansions;
  seed.used_fallback = true;
  if (params.guide.resolution > 0.0 && params.guided_expansions > 0) {
    // The guided search first; its greedy pull can also trap it in front of an opening the
    // whole body needs a run-up for, so the plain one gets the rest of the budget.
    GeodesicGuide guide;
    const Clock::time_point guide_start = Clock::now();
    build_seed_guide(guide, params, search, start_position, goal, field);
    seed.guide_ms = milliseconds_since(guide_start);
    const int guided_budget = std::min(fine.max_expansions, params.guided_expansions);
    // One guided search with `inputs`' grid and at most `budget` expansions; true when it
    // settled the seed (a path, or a failure other than "no path").
    const auto guided = [&](const KinodynamicAstarParams& inputs, int budget) {
      KinodynamicAstarParams p = inputs;
      p.max_expansions = budget;
      seed.search = timed(KinodynamicAstar(p), &guide);
      expansions += seed.search.expansions;
      seed.search.expansions = expansions;
      return seed.search.status != SearchStatus::kNoPathFound || Clock::now() > deadline;
    };
    // The stages (planner.hpp, guided_first_expansions): short fine, coarse, then full fine.
    const bool staged = params.guided_first_expansions > 0 && params.guided_coarse_expansions > 0 &&
                        params.guided_first_expansions < guided_budget;
    if (staged) {
      if (guided(fine, params.guided_first_expansions)) return seed;
      if (guided(search, params.guided_coarse_expansions)) return seed;
    }
    if (guided(fine, guided_budget) || guided_budget >= fine.max_expansions) return seed;
    fine.max_expansions -= guided_budget;
  }
  if (Clock::now() > deadline) return seed;
  seed.search = timed(KinodynamicAstar(fine), nullptr);
  seed.search.expansions += expansions;
  return seed;
}

PieceAllocation seed_piece_allocation(const PlannerParams& params, bool used_fallback) {
  return {.near_duration = used_fallback ? params.target_piece_duration_after_fallback : params.target_piece_duration,
          .free_duration = params.free_piece_duration,
          .near_clearance = used_fallback ? params.near_clearance_after_fallback : params.near_clearance,
          .min_pieces = params.min_pieces,
          .max_pieces = params.max_pieces,
          .shortest_duration = params.shortest_piece_duration};
}

MincoSeed minco_seed_for(const PlannerParams& params, const KinodynamicAstarParams& search, const SeedSearch& found,
                         const DistanceField& field) {
  const WholeBodyBubbles bubbles(search.cable_length, search.payload_radius, search.quadrotor_radius,
                                 search.cable_bubble_radius);
  return allocate_minco_seed(found.search.path, seed_piece_allocation(params, found.used_fallback), bubbles,
                             search.gravity, field);
}

PlannerSettings planner_settings(const PlannerParams& params, const vehicle::Vehicle& vehicle,
                                 const scenario::Scenario& problem) {
  const double f = params.limit_fraction;
  const double v_max = problem.limits.v_max_or(vehicle.v_max);
  const double a_max = problem.limits.a_max_or(vehicle.a_max);
  PlannerSettings out{params.astar, params.optimizer};
  KinodynamicAstarParams& s = out.search;
  s.bounds_min = problem.bounds.min;
  s.bounds_max = problem.bounds.max;
  s.v_max = f * v_max;
  s.a_max = f * a_max;
  s.tension_epsilon = vehicle.taut_margin / f;
  s.gravity = vehicle.gravity;
  s.cable_length = vehicle.cable_length;
  s.payload_radius = vehicle.payload_radius;
  s.quadrotor_radius = vehicle.quad_radius;
  TrajectoryCostParams& c = out.optimizer.cost;
  c.system = SystemParams{vehicle.quad_mass, vehicle.payload_mass, vehicle.cable_length, vehicle.gravity};
  c.payload_radius = vehicle.payload_radius;
  c.quadrotor_radius = vehicle.quad_radius;
  c.limits.thrust_min = vehicle.thrust_min / f;
  c.limits.thrust_max = f * vehicle.thrust_max;
  // f * degrees * pi / 180 in this order (not f * tilt_max()): the same bits as before the
  // vehicle was read at run time.
  c.limits.max_tilt = f * vehicle.tilt_max_deg * std::numbers::pi / 180.0;
  c.limits.max_speed = f * v_max;
  c.limits.max_acceleration = f * a_max;
  c.limits.taut_margin = vehicle.taut_margin / f;
  return out;
}

const OptimizationSeed& retry_start(const OptimizationSeed& seed, const OptimizationResult& failed, int retry) {
  return retry == 1 ? failed.solution : seed;
}

PenaltyTerms violated_terms(const CheckReport& report, const CheckLimits& limits) {
  const double over = 1.0 + limits.tolerance, under = 1.0 - limits.tolerance;
  PenaltyTerms broken = PenaltyTerms::none();
  broken.collision = std::min({report.min_clearance_payload, report.min_clearance_cable,
                               report.min_clearance_quadrotor}) < 0.0;
  broken.thrust = report.max_thrust > over * limits.thrust_max || report.min_thrust < under * limits.thrust_min;
  broken.tilt = report.max_tilt_deg > over * limits.tilt_max_deg;
  broken.speed = report.max_speed > over * limits.v_max;
  broken.acceleration = report.max_acceleration > over * limits.a_max;
  broken.cable_taut = report.min_vertical_acceleration + limits.gravity < under * limits.taut_margin;
  return broken.any() ? broken : PenaltyTerms{};
}

void scale_penalties(TrajectoryCostParams& cost, double factor, const PenaltyTerms& terms) {
  const std::pair<bool, PenaltyTerm*> weights[] = {
      {terms.collision, &cost.collision},           {terms.thrust, &cost.feasibility.thrust},
      {terms.tilt, &cost.feasibility.tilt},         {terms.speed, &cost.feasibility.speed},
      {terms.acceleration, &cost.feasibility.acceleration}, {terms.cable_taut, &cost.feasibility.cable_taut}};
  for (const auto& [scaled, term] : weights) {
    if (scaled) term->weight *= factor;
  }
}

RetriedOptimization optimize_with_retries(TrajectoryOptimizerParams params, const ClearanceField& field,
                                          const OptimizationSeed& seed, const RetryPolicy& policy,
                                          const std::function<std::optional<Rejection>(const OptimizationResult&)>& judge) {
  RetriedOptimization run;
  const OptimizationSeed* start = &seed;
  for (;; ++run.retries) {
    try {
      run.result = TrajectoryOptimizer(params, field).optimize(*start);
    } catch (const std::exception& error) {
      run.failure = error.what();
      return run;
    }
    run.iterations += run.result.iterations;
    run.evaluations += run.result.evaluations;
    const std::optional<Rejection> rejection = judge(run.result);
    run.failure = rejection ? std::optional<std::string>(rejection->reason) : std::nullopt;
    if (!rejection || run.retries >= policy.count) return run;
    scale_penalties(params.cost, policy.weight_factor, policy.stiffen_all ? PenaltyTerms{} : rejection->stiffen);
    // A violation between samples shows at the finer grid; more doublings than that make
    // the evaluations of the later retries, the slow tail, 4x to 16x dearer.
    if (run.retries < policy.sample_doublings) params.cost.samples_per_piece *= 2;
    start = &retry_start(seed, run.result, run.retries + 1);
  }
}

Planner::Planner(const scenario::World& world, const vehicle::Vehicle& vehicle, const PlannerParams& params)
    : world_(world), vehicle_(vehicle), params_(params) {
  params_.validate();
  const Clock::time_point start = Clock::now();
  const scenario::Bounds& bounds = world_.scenario().bounds;
  esdf_ = std::make_unique<Esdf>(world_, bounds.min, bounds.max, params_.esdf);
  map_ms_ = milliseconds_since(start);
}

Planner::~Planner() = default;

PlanOutcome Planner::plan(Backend backend) {
  const Clock::time_point start = Clock::now();
  const scenario::Scenario& problem = world_.scenario();

  PlanOutcome outcome;
  TrajectoryFile& file = outcome.file;
  file.scenario = problem.name;
  file.backend = to_string(backend);
  file.yaw.value = problem.start.yaw;
  file.stats["time_ms.map"] = map_ms_;
  file.vehicle = vehicle::planning_record(vehicle_);
  const auto fail = [&](const std::string& reason) -> PlanOutcome& {
    file.status = "failed";
    file.reason = reason;
    file.stats["time_ms.total"] = milliseconds_since(start);
    outcome.exit_code = 3;
    return outcome;
  };

  if (auto contact = hanging_contact(world_, vehicle_, problem.start.payload)) {
    return fail("start in collision: " + *contact);
  }
  if (auto contact = hanging_contact(world_, vehicle_, problem.goal.payload)) {
    return fail("goal in an obstacle: " + *contact);
  }

  // A wall whose every window is smaller than the hanging system can become at its
  // largest lean: no trajectory exists (passage_condition.hpp), so no search is run.
  const PassageVerdict passage = check_passages(problem, vehicle_);
  if (passage.impassable) return fail("impassable: " + passage.reason);

  // Front end.
  PlannerSettings settings = planner_settings(params_, vehicle_, problem);
  KinodynamicAstarParams& search = settings.search;
  const SeedSearch seed_search = search_seed(params_, search, problem.start.payload, Eigen::Vector3d::Zero(),
                                             problem.goal.payload, DistanceFieldRef<Esdf>(*esdf_));
  const KinodynamicAstarResult& path = seed_search.search;
  file.stats["time_ms.frontend"] = milliseconds_since(start);
  file.stats["expansions"] = path.expansions;
  if (seed_search.used_fallback) file.stats["time_ms.guide"] = seed_search.guide_ms;
  if (path.status == SearchStatus::kStartInCollision) {
    return fail("start in collision: the hanging system is within the search safety margin (" +
                std::to_string(search.safety_margin) + " m) of a solid");
  }
  if (path.status == SearchStatus::kGoalInCollision) {
    return fail("goal in an obstacle's safety margin: the hanging system at the goal is within " +
                std::to_string(search.safety_margin) + " m of a solid");
  }
  if (!path.ok()) return fail("no path found: " + path.message);

  // Back end: MINCO seed from the path, both ends at rest.
  const Clock::time_point backend_start = Clock::now();
  const MincoSeed resampled = minco_seed_for(params_, search, seed_search, DistanceFieldRef<Esdf>(*esdf_));
  const int pieces = static_cast<int>(resampled.durations.size());
  OptimizationSeed seed;
  seed.head.col(0) = problem.start.payload;
  seed.tail.col(0) = problem.goal.payload;
  seed.points = resampled.intermediate_points;
  seed.durations = resampled.durations;

  TrajectoryOptimizerParams& optimizer_params = settings.optimizer;
  TrajectoryCostParams& cost = optimizer_params.cost;

  CheckLimits check_limits = CheckLimits::for_vehicle(vehicle_, problem);
  check_limits.sample_step = params_.check_sample_step;
  const bool ipopt_from_seed = params_.ipopt_start == PlannerParams::IpoptStart::kSeed;
  const auto solve_ipopt = [&](const OptimizationSeed& start_point) -> PlanOutcome& {
    file.stats["pieces"] = pieces;
    // Ipopt's own time (from the seed: with the seed's resampling, as for L-BFGS).
    const Clock::time_point ipopt_timer = ipopt_from_seed ? backend_start : Clock::now();
    const std::optional<std::string> failure =
        solve_offline(world_, *esdf_, params_.ipopt, params_.ipopt_samples_per_piece, start_point, cost, check_limits, outcome);
    file.stats["time_ms.backend"] = milliseconds_since(ipopt_timer) - file.stats["time_ms.check"];
    if (failure) return fail(*failure);
    file.status = "ok";
    file.stats["time_ms.total"] = milliseconds_since(start);
    outcome.exit_code = 0;
    return outcome;
  };
  if (backend == Backend::kIpopt && ipopt_from_seed) return solve_ipopt(seed);
  const ClearanceFieldRef<Esdf> field(*esdf_);
  double check_ms = 0.0;
  const RetriedOptimization run = optimize_with_retries(
      optimizer_params, field, seed, params_.retry,
      [&](const OptimizationResult& result) -> std::optional<Rejection> {
        const Clock::time_point check_start = Clock::now();
        outcome.check = check_trajectory(world_, result.trajectory, check_limits);
        check_ms += milliseconds_since(check_start);
        if (outcome.check.valid) return std::nullopt;
        return Rejection{outcome.check.failures.empty() ? "check failed" : outcome.check.failures.front(),
                         violated_terms(outcome.check, check_limits)};
      });
  const OptimizationResult& result = run.result;
  if (backend == Backend::kIpopt) {
    // Ipopt from the real-time answer: a check that it is close to a local optimum.
    if (run.failure) return fail("the L-BFGS answer Ipopt was to start from failed: " + *run.failure);
    file.stats["lbfgs.objective"] = result.breakdown.energy + result.breakdown.time;
    file.stats["lbfgs.time_ms"] = milliseconds_since(backend_start);
    return solve_ipopt(result.solution);
  }
  file.trajectory = result.trajectory;
  file.stats["time_ms.backend"] = milliseconds_since(backend_start) - check_ms;
  file.stats["time_ms.check"] = check_ms;
  file.stats["iterations"] = run.iterations;
  file.stats["evaluations"] = run.evaluations;
  file.stats["cost"] = result.cost;
  // Energy + time alone: what both backends minimise (the Ipopt one has no penalties).
  file.stats["objective"] = result.breakdown.energy + result.breakdown.time;
  file.stats["pieces"] = pieces;
  file.stats["retries"] = run.retries;
  if (run.failure) return fail("optimiser did not reach feasibility: " + *run.failure);
  file.status = "ok";
  file.stats["time_ms.total"] = milliseconds_since(start);
  outcome.exit_code = 0;
  return outcome;
}

}  // namespace autotrans::planner
