#pragma once
// The AutoTrans planner facade: scenario world -> ESDF -> kinodynamic A* seed -> MINCO
// spatio-temporal optimisation -> independent check (with bounded retries at higher penalty
// weights) -> an autotrans-trajectory/1 result. World frame ENU, SI units; the vehicle is
// a vehicle::Vehicle given at run time (config/vehicle.yaml, or the file a scenario names)
// with the scenario's limit overrides, and the result records it (TrajectoryFile::vehicle).
//
// Parameters: config/planner.yaml is the single source of truth (PlannerParams::from_file;
// the struct defaults equal that file, a test asserts it).
//
// Limits: the search and the optimiser aim at `limit_fraction` of the vehicle's limits
// (speed, acceleration, thrust maximum, tilt; the thrust minimum and the taut-cable margin
// are raised by the same fraction), so a penalty method that approaches its bounds from
// outside still lands inside the checker's 2 % tolerance.
//
// Retries: when the optimised trajectory fails check_trajectory, the optimiser is restarted
// (retry_start: the first time from its own result, usually a near miss; after that from
// the front end's seed, because a failed result can sit in a basin no heavier penalty
// leaves, e.g. near-zero thrust with the tilt flipped in the gap family) with the weights
// of the penalty terms whose limits the check found broken (`RetryPolicy::stiffen_all`:
// every collision and feasibility weight) multiplied by `weight_factor` and, on the first
// `sample_doublings` retries, the quadrature samples per piece doubled (a violation
// between samples shows on the finer grid), at most `count` times; then the plan fails
// with the checker's first failure.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/ipopt_backend.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/planner/trajectory.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/planner/trajectory_optimizer.hpp"
#include "autotrans/scenario/world.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::runtime {
class ParamSchema;
class Params;
}  // namespace autotrans::runtime

namespace autotrans::planner {

enum class Backend { kLbfgs, kIpopt };
const char* to_string(Backend backend);  // "lbfgs", "ipopt"

// The offline backend's problem from a seed: the same limits, bubbles, margin and
// energy + time cost as the real-time optimiser's, with the limits as constraints at
// `samples_per_piece` points per piece (0: cost.samples_per_piece).
IpoptProblem ipopt_problem(const OptimizationSeed& seed, const TrajectoryCostParams& cost, int samples_per_piece,
                           const Esdf& esdf);

// A subset of the optimiser's penalty terms (TrajectoryCostParams: collision and the five
// feasibility terms); default all.
struct PenaltyTerms {
  bool collision = true, thrust = true, tilt = true, speed = true, acceleration = true, cable_taut = true;
  static PenaltyTerms none() { return {false, false, false, false, false, false}; }
  bool any() const { return collision || thrust || tilt || speed || acceleration || cable_taut; }
};

// How the L-BFGS backend retries after the independent check rejects its result
// (config/planner.yaml `retries`; see Retries above).
struct RetryPolicy {
  int count = 4;                 // >= 0, restarts after a failed check
  double weight_factor = 10.0;   // > 1, weight multiplier of the stiffened terms per restart
  int sample_doublings = 1;      // >= 0, the first restarts that double samples_per_piece
  bool stiffen_all = false;      // true: every term per restart, not only the broken ones
};

struct PlannerParams {
  // Search settings; the scenario-dependent fields (bounds, v_max, a_max, vehicle geometry,
  // gravity, tension_epsilon) are overwritten by the Planner for each scenario.
  KinodynamicAstarParams astar;
  // Cost weights, quadrature, margins and L-BFGS settings; `cost.limits`, `cost.system` and
  // the radii are overwritten by the Planner from the vehicle and scenario.
  TrajectoryOptimizerParams optimizer;
  EsdfParams esdf;
  // When the search finds no path, it runs once more with this many input samples per
  // axis (0: no second search).
  int fallback_input_samples_per_axis = 5;
  /// Wall-clock budget of the whole seed search (every stage), ms; 0: none (expansion
  /// budgets only, the same answer on every machine: what lockstep flights use).
  double search_time_budget_ms = 0.0;
  /// Swing inputs of the fallback search (KinodynamicAstarParams::lean_input_azimuths; 0: none).
  int fallback_lean_azimuths = 8;
  // With a fallback configured, the first search gives up after this many expansions
  // (a coarse grid that cannot pass a low slot exhausts itself slowly).
  int fallback_after_expansions = 600;
  // The fallback search's heuristic follows a geodesic guide (geodesic_guide.hpp) over
  // the start-goal box grown by guide.margin; guide.min_clearance is set to the payload
  // radius by search_seed. guide_resolution 0 turns the guide off.
  GeodesicGuideParams guide;
  // Budget of the guided fallback search; if it finds nothing, an unguided one runs with
  // the rest of astar.max_expansions (0: no guided search).
  int guided_expansions = 30000;
  // The guided fallback runs in stages. First the fine inputs for at most
  // guided_first_expansions: a slot's swing needs them, but few expansions (gap scenes 100
  // to 5,000). Then the configured coarse inputs, guided, for at most
  // guided_coarse_expansions: a long way round to a far door, where every fine expansion
  // costs 125 children against 27 (geb079 north_room: 14,500 fine expansions, or about
  // 4,000 coarse ones). Then the fine inputs again for all of guided_expansions. Either 0:
  // one fine guided search, as before the stages.
  int guided_first_expansions = 2000;
  int guided_coarse_expansions = 5000;
  // MINCO pieces of a seed (allocate_minco_seed): at most target_piece_duration long where
  // the hanging system is within near_clearance of a solid, at most free_piece_duration
  // elsewhere; count clamped to [min_pieces, max_pieces].
  double target_piece_duration = 1.0;  // s
  // The near target when the seed needed the fallback search: such paths change
  // acceleration (cable lean) quickly, and a denser MINCO seed keeps to them.
  double target_piece_duration_after_fallback = 0.7;  // s
  double free_piece_duration = 2.0;    // s, >= both targets above
  double near_clearance = 0.5;         // m, whole-body surface clearance
  // The same after the fallback search: its manoeuvres (a swing through a low slot) are
  // set up well before the solid, so the dense pieces start farther out.
  double near_clearance_after_fallback = 2.0;  // m
  int min_pieces = 2;                  // clamp of that count
  int max_pieces = 40;
  // No seed piece shorter than this (PieceAllocation::shortest_duration), s.
  double shortest_piece_duration = 0.25;
  double limit_fraction = 0.95;        // (0, 1], fraction of the limits planned for
  RetryPolicy retry;                   // after a failed check (Retries above)
  double check_sample_step = 0.002;    // s, sampling of the independent check (spec: <= 2 ms)
  IpoptOptions ipopt;                  // the offline-checking backend (Backend::kIpopt)
  // Where Ipopt starts: the front end's seed (the same start as L-BFGS, for the time
  // comparison), or the real-time L-BFGS answer (a local-optimality check of that answer;
  // the outcome's stats then also hold the L-BFGS figures under "lbfgs.*").
  enum class IpoptStart { kSeed, kLbfgs };
  IpoptStart ipopt_start = IpoptStart::kSeed;
  // Ipopt's constraint samples per piece; 0: the optimiser's cost.samples_per_piece.
  int ipopt_samples_per_piece = 0;

  PlannerParams();  // defaults = config/planner.yaml
  // Throws std::invalid_argument naming the field ("PlannerParams.retries").
  void validate() const;

  // Reads a planner YAML file (every key optional, unknown key = error) and then the
  // "key=value" overrides; throws runtime::ConfigError naming file, line and key.
  static PlannerParams from_file(const std::string& yaml_path,
                                 const std::vector<std::string>& overrides);
  // The schema of the file (keys, defaults, ranges, docs) and the conversion from values.
  static runtime::ParamSchema schema();
  static PlannerParams from_params(const runtime::Params& values);
};

struct PlanOutcome {
  // status "ok"/"failed", reason, trajectory, backend, stats: time_ms.{total, frontend,
  // backend, check, map}, iterations, evaluations, cost, pieces, retries, expansions.
  // time_ms.total runs from plan() to the result (front end + back end + the independent
  // checks, which time_ms.check reports alone); time_ms.map is the ESDF build.
  TrajectoryFile file;
  CheckReport check;  // independent check of the result (when a trajectory exists)
  int exit_code = 3;  // 0 ok, 3 failed
};

// The search and optimiser settings of one problem: the configured ones aimed at
// limit_fraction of the vehicle's limits, with the scenario's overrides and bounds, and
// the vehicle's masses, cable length and radii. One rule for the facade and for
// replanning from a moving state.
struct PlannerSettings {
  KinodynamicAstarParams search;
  TrajectoryOptimizerParams optimizer;
};
PlannerSettings planner_settings(const PlannerParams& params, const vehicle::Vehicle& vehicle,
                                 const scenario::Scenario& problem);

// The front end's seed: the search with the configured input grid (at most
// fallback_after_expansions expansions when a fallback follows), then, after "no path",
// the search with fallback_input_samples_per_axis: guided (geodesic guide; in the stages
// of guided_first_expansions, guided_coarse_expansions and guided_expansions), then, if
// that finds nothing, unguided with max_expansions - guided_expansions (`expansions`
// counts them all).
// The hanging system as the geodesic guide's body: the payload sphere, three points up the
// cable (clearance l / 8, so every cable point is covered) and the quadrotor sphere, each
// with the search's safety margin.
std::vector<GuidePoint> hanging_guide_body(const KinodynamicAstarParams& search);

struct SeedSearch {
  KinodynamicAstarResult search;
  bool used_fallback = false;  // the second search ran
  double guide_ms = 0.0;       // wall time spent building the fallback's geodesic guide
};
SeedSearch search_seed(const PlannerParams& params, const KinodynamicAstarParams& search,
                       const Eigen::Vector3d& start_position, const Eigen::Vector3d& start_velocity,
                       const Eigen::Vector3d& goal, const DistanceField& field);

// How the seed path is cut into MINCO pieces (near target depends on used_fallback).
PieceAllocation seed_piece_allocation(const PlannerParams& params, bool used_fallback);

// The MINCO seed of a successful search: its path cut by allocate_minco_seed with
// seed_piece_allocation and the search's whole-body bubbles.
MincoSeed minco_seed_for(const PlannerParams& params, const KinodynamicAstarParams& search, const SeedSearch& found,
                         const DistanceField& field);

// Where retry number `retry` (1, 2, ...) starts: the failed result for the first, the
// front end's seed after that (see Retries above).
const OptimizationSeed& retry_start(const OptimizationSeed& seed, const OptimizationResult& failed, int retry);

// The terms whose limits `report` shows broken against `limits` (with its tolerance): a
// body's clearance below 0 -> collision, thrust outside [f_min, f_max] -> thrust, and so
// on. All terms when the extremes show none (a failure they do not tell: start or goal
// state, bounds).
PenaltyTerms violated_terms(const CheckReport& report, const CheckLimits& limits);

// Multiplies the weights of `terms` by factor: one retry step.
void scale_penalties(TrajectoryCostParams& cost, double factor, const PenaltyTerms& terms = {});

// Why an optimised trajectory was not accepted, and the terms it broke (the next retry
// stiffens them).
struct Rejection {
  std::string reason;
  PenaltyTerms stiffen;
};

// The L-BFGS backend with its retries (see Retries above), shared by Planner::plan and
// replanning: optimises from `seed`; `judge` says why a result is not acceptable and which
// terms it broke (nullopt: accepted); up to `policy.count` restarts, each with those terms'
// weights (every term with `stiffen_all`) x weight_factor, cumulative, the quadrature
// samples doubled on the first `sample_doublings` of them, and retry_start's start point.
// An optimiser exception (e.g. a singular MINCO system at extreme times) ends the run with
// its message.
struct RetriedOptimization {
  OptimizationResult result;           // the last result
  std::optional<std::string> failure;  // why the last result was not accepted
  int retries = 0;                     // restarts made
  int iterations = 0;                  // over all runs
  int evaluations = 0;
};
RetriedOptimization optimize_with_retries(TrajectoryOptimizerParams params, const ClearanceField& field,
                                          const OptimizationSeed& seed, const RetryPolicy& policy,
                                          const std::function<std::optional<Rejection>(const OptimizationResult&)>& judge);

class Planner {
 public:
  // Builds the ESDF over the scenario bounds (its time is stats time_ms.map). Throws
  // std::invalid_argument for invalid params.
  Planner(const scenario::World& world, const vehicle::Vehicle& vehicle, const PlannerParams& params);
  ~Planner();

  // From the scenario's start to its goal, both at rest. Reasons on failure: "ipopt backend
  // not built", "start in collision: ...", "goal in an obstacle: ...", "no path found: ...",
  // "optimiser did not reach feasibility: <first failure of the check>".
  PlanOutcome plan(Backend backend = Backend::kLbfgs);

  const Esdf& esdf() const { return *esdf_; }
  const PlannerParams& params() const { return params_; }
  const vehicle::Vehicle& vehicle() const { return vehicle_; }

 private:
  scenario::World world_;
  vehicle::Vehicle vehicle_;
  PlannerParams params_;
  std::unique_ptr<Esdf> esdf_;
  double map_ms_ = 0.0;
};

}  // namespace autotrans::planner
