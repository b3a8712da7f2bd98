// The independent check agrees with the passage condition (passage_condition.hpp): for
// scenes the condition calls impassable, the planner (both backends, generous budgets) and
// both optimisers run directly from a seed through the window find nothing the check
// accepts, and that seed, valid when the window is larger, collides. About 45 s: its own
// binary, ctest label "slow".
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "autotrans/planner/passage_condition.hpp"
#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {
namespace {

const std::string kSource = AUTOTRANS_SOURCE_DIR;

vehicle::Vehicle configured_vehicle() { return vehicle::load_vehicle_file(kSource + "/config/vehicle.yaml"); }

// A piece of a wall: [v0, v1] along the wall (y), [z0, z1] up, the wall's full thickness.
struct Piece { double v0, v1, z0, z1; };

// A floor-to-ceiling wall with one window y in [w0, w1], z in [h0, h1]; pieces reach
// +-extent along the wall.
std::vector<Piece> one_window(double w0, double w1, double h0, double h1, double extent, double ceiling) {
  return {{-extent, extent, 0.0, h0}, {-extent, extent, h1, ceiling}, {-extent, w0, h0, h1}, {w1, extent, h0, h1}};
}

void add_axis_aligned(scenario::Scenario& s, double x0, double x1, const std::vector<Piece>& pieces) {
  for (const Piece& p : pieces) s.obstacles.push_back(scenario::AxisAlignedBox{{x0, p.v0, p.z0}, {x1, p.v1, p.z1}});
}

// A 10 m room with a floor-to-ceiling wall at x = 4 (thickness d) and one 0.9 m wide
// window of the given height centred at z = 1.4 m.
struct TightScene {
  const char* name;
  double thickness, window_height, a_max;
};

scenario::Scenario tight_room(const TightScene& scene) {
  scenario::Scenario s;
  s.name = scene.name;
  s.bounds = {{-1.0, -2.0, 0.0}, {9.0, 2.0, 3.0}};
  s.start.payload = {0.0, 0.0, 1.3};
  s.goal.payload = {8.0, 0.0, 1.3};
  s.limits.a_max = scene.a_max;
  const double h = 0.5 * scene.window_height;
  add_axis_aligned(s, 4.0 - 0.5 * scene.thickness, 4.0 + 0.5 * scene.thickness,
                   one_window(-0.45, 0.45, 1.4 - h, 1.4 + h, 2.0, 3.0));
  return s;
}

// A slow rest-to-rest MINCO along the straight line, the hanging system centred on the
// window at the wall (payload l/2 + (r_Q - r_L)/2 below the window centre): 8 pieces over
// 12 s, accelerations under 1 m/s^2, so the cable hangs almost straight.
OptimizationSeed straight_seed(const scenario::Scenario& s, const vehicle::Vehicle& v) {
  OptimizationSeed seed;
  seed.head.col(0) = s.start.payload;
  seed.tail.col(0) = s.goal.payload;
  const double z = 1.4 - 0.5 * (v.cable_length + v.quad_radius - v.payload_radius);
  const std::vector<double> xs = {1.0, 2.5, 3.4, 4.0, 4.6, 5.5, 7.0};
  seed.points.resize(3, static_cast<int>(xs.size()));
  for (size_t k = 0; k < xs.size(); ++k) {
    const double height = (xs[k] < 2.0 || xs[k] > 6.0) ? 1.3 : z;
    seed.points.col(static_cast<int>(k)) = Eigen::Vector3d(xs[k], 0.0, height);
  }
  seed.durations = Eigen::VectorXd::Constant(static_cast<int>(xs.size()) + 1, 1.5);
  return seed;
}

PayloadTrajectory trajectory_of(const OptimizationSeed& seed) {
  Minco minco;
  minco.set_conditions(seed.head, seed.tail, static_cast<int>(seed.durations.size()));
  minco.set_parameters(seed.points, seed.durations);
  return to_payload_trajectory(minco);
}

bool collides(const CheckReport& report) {
  return std::min({report.min_clearance_payload, report.min_clearance_cable, report.min_clearance_quadrotor}) < 0.0;
}

// Ipopt from `seed` on the planner's own problem (as Planner::plan's offline backend).
PayloadTrajectory ipopt_from(const OptimizationSeed& seed, const TrajectoryCostParams& cost, const Esdf& esdf,
                             const IpoptOptions& options, std::string& status) {
  const IpoptResult result = solve_with_ipopt(ipopt_problem(seed, cost, 0, esdf), options);
  status = result.status;
  OptimizationSeed solution = seed;
  solution.points = result.points;
  solution.durations = result.durations;
  return trajectory_of(solution);
}

// Scenes the condition calls impassable (the third at a_max 6, where the cable may lean
// 38.6 deg and a 0.25 m wall needs 0.43 m): the planner with generous budgets, and both
// optimisers run directly from a seed through the window, produce nothing the
// independent check accepts; and the seed itself, valid with a 1.2 m window, collides.
TEST(PassagePlanner, ImpassableScenesHaveNoValidTrajectory) {
  const vehicle::Vehicle v = configured_vehicle();
  // Generous: 4x the search budget (200,000 expansions), 3x the guided one, 6 retries.
  // Ipopt is capped at 150 iterations and 3 s per solve to keep the test under a minute:
  // from the seed through the window it runs into the time cap with an iterate that still
  // collides (the check decides, capped or not). The search takes about 5 s per plan.
  const PlannerParams params = PlannerParams::from_file(
      kSource + "/config/planner.yaml",
      {"search.time_budget_ms=0", "search.max_expansions=200000", "search.guided_expansions=100000", "search.guided_first_expansions=20000",
       "search.guided_coarse_expansions=20000", "retries.count=6", "ipopt.max_iterations=150",
       "ipopt.max_cpu_seconds=3"});
  for (const TightScene& scene : {TightScene{"wall-0.40-window-0.80", 0.40, 0.80, 4.0},
                                  TightScene{"wall-0.30-window-0.85", 0.30, 0.85, 4.0},
                                  TightScene{"wall-0.25-window-0.42-amax-6", 0.25, 0.42, 6.0}}) {
    SCOPED_TRACE(scene.name);
    const scenario::Scenario s = tight_room(scene);
    const PassageVerdict verdict = check_passages(s, v);
    ASSERT_TRUE(verdict.impassable);
    EXPECT_GT(verdict.need_height, scene.window_height);
    std::printf("%s: %s\n", scene.name, verdict.reason.c_str());

    const scenario::World world(s);
    const CheckLimits limits = CheckLimits::for_vehicle(v, s);
    // The hand-made trajectory through the window centre collides here, and passes the
    // check when the window is 1.2 m high: the scene is tight, the trajectory otherwise fine.
    const OptimizationSeed seed = straight_seed(s, v);
    const CheckReport straight = check_trajectory(world, trajectory_of(seed), limits);
    EXPECT_FALSE(straight.valid);
    EXPECT_TRUE(collides(straight));
    TightScene roomy = scene;
    roomy.window_height = 1.2;
    const scenario::Scenario open = tight_room(roomy);
    const CheckReport fits = check_trajectory(scenario::World(open), trajectory_of(seed), limits);
    EXPECT_TRUE(fits.valid) << (fits.failures.empty() ? "" : fits.failures.front());

    // The planner, both backends.
    Planner planner(world, v, params);
    for (const Backend backend : {Backend::kLbfgs, Backend::kIpopt}) {
      const PlanOutcome outcome = planner.plan(backend);
      EXPECT_TRUE(outcome.exit_code != 0 || !outcome.check.valid) << to_string(backend);
      std::printf("  planner %s: %s (%.0f ms)\n", to_string(backend), outcome.file.reason.c_str(),
                  outcome.file.stats.at("time_ms.total"));
    }

    // Below the search: both optimisers from the seed through the window.
    const PlannerSettings settings = planner_settings(params, v, s);
    const ClearanceFieldRef<Esdf> field(planner.esdf());
    const RetriedOptimization run =
        optimize_with_retries(settings.optimizer, field, seed, params.retry,
                              [&](const OptimizationResult& result) -> std::optional<Rejection> {
                                const CheckReport report = check_trajectory(world, result.trajectory, limits);
                                if (report.valid) return std::nullopt;
                                return Rejection{report.failures.front(), violated_terms(report, limits)};
                              });
    EXPECT_TRUE(run.failure.has_value());
    EXPECT_FALSE(check_trajectory(world, run.result.trajectory, limits).valid);
    std::printf("  lbfgs from the seed, %d retries: %s\n", run.retries, run.failure.value_or("valid").c_str());
    std::string status;
    const PayloadTrajectory ipopt = ipopt_from(seed, settings.optimizer.cost, planner.esdf(), params.ipopt, status);
    const CheckReport ipopt_check = check_trajectory(world, ipopt, limits);
    EXPECT_FALSE(ipopt_check.valid);
    std::printf("  ipopt from the seed (%s): %s\n", status.c_str(),
                ipopt_check.failures.empty() ? "valid" : ipopt_check.failures.front().c_str());
  }
}

}  // namespace
}  // namespace autotrans::planner
