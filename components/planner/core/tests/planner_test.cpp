// The planner facade end to end: conformance scenarios and a generated wall-with-gap scene
// plan and pass the independent check; a goal inside an obstacle, a start in collision and
// the missing Ipopt backend fail with exit code 3 and their reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/scenario_families.hpp"

namespace autotrans::planner {
namespace {

const std::string kSource = AUTOTRANS_SOURCE_DIR;

// Tests must not depend on how fast this machine is: the seed search's wall-clock budget
// (search.time_budget_ms) is off, its expansion budgets stay.
constexpr const char* kNoTimeBudget = "search.time_budget_ms=0";
PlannerParams config() { return PlannerParams::from_file(kSource + "/config/planner.yaml", {kNoTimeBudget}); }

std::string failures(const PlanOutcome& outcome) {
  std::string all = outcome.file.reason + "\n";
  for (const std::string& line : outcome.check.failures) all += line + "\n";
  return all;
}

void expect_success(const scenario::Scenario& problem) {
  const scenario::World world(problem);
  Planner planner(world, vehicle::default_vehicle(), config());
  const PlanOutcome outcome = planner.plan();
  EXPECT_EQ(outcome.exit_code, 0) << problem.name << ": " << failures(outcome);
  EXPECT_EQ(outcome.file.status, "ok");
  EXPECT_TRUE(outcome.check.valid) << failures(outcome);
  EXPECT_EQ(outcome.file.backend, "lbfgs");
  EXPECT_EQ(outcome.file.scenario, problem.name);
  const PayloadTrajectory& trajectory = outcome.file.trajectory;
  ASSERT_FALSE(trajectory.empty());
  EXPECT_EQ(trajectory.degree(), 7);
  EXPECT_LT((trajectory.position(trajectory.duration()) - problem.goal.payload).norm(), 1e-6);
  EXPECT_LT((trajectory.position(0.0) - problem.start.payload).norm(), 1e-9);
  EXPECT_EQ(outcome.file.stats.at("pieces"), double(trajectory.pieces().size()));
  EXPECT_GT(outcome.file.stats.at("iterations"), 0.0);
  EXPECT_GT(outcome.file.stats.at("time_ms.map"), 0.0);
  EXPECT_GE(outcome.file.stats.at("time_ms.total"), outcome.file.stats.at("time_ms.backend"));
}

TEST(Planner, ConformanceScenariosPlanAndPassTheCheck) {
  int scenarios = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(kSource + "/tests/conformance/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenarios;
    expect_success(scenario::load_scenario(entry.path().string()));
  }
  EXPECT_GE(scenarios, 2);
}

// An empty room [-1, x_max] x [-y_half, y_half] x [0, 3] m from start to goal.
scenario::Scenario room(const std::string& name, double x_max, double y_half,
                        const Eigen::Vector3d& start, const Eigen::Vector3d& goal) {
  scenario::Scenario s;
  s.name = name;
  s.bounds = {Eigen::Vector3d(-1.0, -y_half, 0.0), Eigen::Vector3d(x_max, y_half, 3.0)};
  s.start.payload = start;
  s.goal.payload = goal;
  return s;
}

scenario::Scenario wall_with_gap() {
  scenario::Scenario s = room("wall-with-gap", 8.0, 3.0, {0.0, 1.0, 1.0}, {7.0, -1.0, 1.2});
  // A floor-to-ceiling wall at x = 3.8..4.2 with a 0.9 m wide vertical gap at y = -0.2..0.7.
  s.obstacles.push_back(scenario::AxisAlignedBox{{3.8, -3.0, 0.0}, {4.2, -0.2, 3.0}});
  s.obstacles.push_back(scenario::AxisAlignedBox{{3.8, 0.7, 0.0}, {4.2, 3.0, 3.0}});
  return s;
}

TEST(Planner, GeneratedWallWithGapPlansAndPassesTheCheck) { expect_success(wall_with_gap()); }

// A thin plate across the room with a 1.05 m high horizontal slot: the hanging system
// (0.97 m from payload bottom to quadrotor top) plus both 0.1 m safety margins does not fit
// upright, so the coarse search finds nothing and the fallback search with the raised
// a_max (10 m/s^2) is needed.
TEST(Planner, LowHorizontalSlotWithRaisedAccelerationLimitPlansAndPassesTheCheck) {
  scenario::Scenario s = room("low-slot", 9.0, 2.0, {0.0, 0.0, 1.2}, {8.0, 0.0, 1.2});
  s.limits.a_max = 10.0;
  s.obstacles.push_back(scenario::AxisAlignedBox{{3.95, -2.0, 0.0}, {4.05, 2.0, 0.8}});
  s.obstacles.push_back(scenario::AxisAlignedBox{{3.95, -2.0, 1.85}, {4.05, 2.0, 3.0}});
  expect_success(s);
}

// Seeds from the fallback search get shorter pieces near solids (0.7 s instead of 1 s),
// starting farther out (2 m of whole-body clearance instead of 0.5 m); in free space both
// get 2 s pieces.
TEST(Planner, SeedPieceAllocationIsDenserAfterTheFallbackSearch) {
  const PlannerParams params = config();
  const PieceAllocation coarse = seed_piece_allocation(params, false), fine = seed_piece_allocation(params, true);
  EXPECT_DOUBLE_EQ(coarse.near_duration, 1.0);
  EXPECT_DOUBLE_EQ(fine.near_duration, 0.7);
  EXPECT_DOUBLE_EQ(coarse.near_clearance, 0.5);
  EXPECT_DOUBLE_EQ(fine.near_clearance, 2.0);
  for (const PieceAllocation& a : {coarse, fine}) {
    EXPECT_DOUBLE_EQ(a.free_duration, 2.0);
    EXPECT_EQ(a.min_pieces, params.min_pieces);
    EXPECT_EQ(a.max_pieces, params.max_pieces);
  }
}

// The first retry continues from the failed result, later ones restart from the seed.
TEST(Planner, RetriesStartFromTheResultOnceThenFromTheSeed) {
  OptimizationSeed seed;
  seed.points = Eigen::Matrix3Xd::Constant(3, 2, 1.0);
  OptimizationResult failed;
  failed.solution.points = Eigen::Matrix3Xd::Constant(3, 2, 2.0);
  EXPECT_EQ(&retry_start(seed, failed, 1), &failed.solution);
  EXPECT_EQ(&retry_start(seed, failed, 2), &seed);
  EXPECT_EQ(&retry_start(seed, failed, 4), &seed);
}

// A retry stiffens the terms whose limits the check's extremes show broken (beyond its
// tolerance), each by the factor, and leaves the others; a failure the extremes do not show
// stiffens every term.
TEST(Planner, RetriesStiffenTheTermsTheCheckFoundBroken) {
  const CheckLimits limits(vehicle::default_vehicle());
  CheckReport report;  // extremes just inside every limit's tolerance
  report.min_clearance_payload = report.min_clearance_cable = report.min_clearance_quadrotor = 0.0;
  report.min_thrust = 0.99 * limits.thrust_min;
  report.max_thrust = 1.01 * limits.thrust_max;
  report.max_tilt_deg = 1.01 * limits.tilt_max_deg;
  report.max_speed = 1.01 * limits.v_max;
  report.max_acceleration = 1.01 * limits.a_max;
  report.min_vertical_acceleration = -limits.gravity + 0.99 * limits.taut_margin;
  const PenaltyTerms none_broken = violated_terms(report, limits);
  EXPECT_TRUE(none_broken.collision && none_broken.thrust && none_broken.tilt && none_broken.speed &&
              none_broken.acceleration && none_broken.cable_taut);

  report.max_speed = 1.03 * limits.v_max;
  report.max_tilt_deg = 1.03 * limits.tilt_max_deg;
  PenaltyTerms broken = violated_terms(report, limits);
  EXPECT_TRUE(broken.speed && broken.tilt);
  EXPECT_FALSE(broken.collision || broken.thrust || broken.acceleration || broken.cable_taut);
  report.max_speed = 1.01 * limits.v_max;
  report.max_tilt_deg = 1.01 * limits.tilt_max_deg;
  report.min_clearance_cable = -1e-3;
  report.min_vertical_acceleration = -limits.gravity + 0.97 * limits.taut_margin;
  broken = violated_terms(report, limits);
  EXPECT_TRUE(broken.collision && broken.cable_taut);
  EXPECT_FALSE(broken.thrust || broken.tilt || broken.speed || broken.acceleration);
  report.min_clearance_cable = 0.0;
  report.min_vertical_acceleration = -limits.gravity + 0.99 * limits.taut_margin;
  report.min_thrust = 0.97 * limits.thrust_min;
  report.max_acceleration = 1.03 * limits.a_max;
  broken = violated_terms(report, limits);
  EXPECT_TRUE(broken.thrust && broken.acceleration);
  EXPECT_FALSE(broken.collision || broken.tilt || broken.speed || broken.cable_taut);

  TrajectoryCostParams cost;
  const TrajectoryCostParams before = cost;
  PenaltyTerms terms = PenaltyTerms::none();
  terms.speed = terms.collision = true;
  scale_penalties(cost, 10.0, terms);
  EXPECT_DOUBLE_EQ(cost.collision.weight, 10.0 * before.collision.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.speed.weight, 10.0 * before.feasibility.speed.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.thrust.weight, before.feasibility.thrust.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.tilt.weight, before.feasibility.tilt.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.acceleration.weight, before.feasibility.acceleration.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.cable_taut.weight, before.feasibility.cable_taut.weight);
  scale_penalties(cost, 10.0);  // every term
  EXPECT_DOUBLE_EQ(cost.collision.weight, 100.0 * before.collision.weight);
  EXPECT_DOUBLE_EQ(cost.feasibility.cable_taut.weight, 10.0 * before.feasibility.cable_taut.weight);
  EXPECT_DOUBLE_EQ(cost.collision.smoothing, before.collision.smoothing);
}

// Gap scenes that once failed: 1-8 and 1-27 with 1 s pieces; 2-3 when every retry restarted
// from the last failed result (it stayed at near-zero thrust with the tilt flipped); 5-15 when
// only the guided fallback search ran (its pull to the slot trapped it). The coarse
// search finds no way through the low slot, the fallback does, and the optimiser reaches
// a trajectory the check accepts.
TEST(Planner, GapFamilyScenesThatNeedTheFallbackPlanAndPassTheCheck) {
  for (const auto& [family_seed, index] : {std::pair{1, 8}, std::pair{1, 27}, std::pair{2, 3}, std::pair{5, 15}}) {
    const scenario::Scenario problem = generate_scenario(ScenarioFamily::kGap, family_seed, index);
    const scenario::World world(problem);
    const Esdf esdf(world, problem.bounds.min, problem.bounds.max, config().esdf);
    const PlannerSettings settings = planner_settings(config(), vehicle::default_vehicle(), problem);
    const SeedSearch seed = search_seed(config(), settings.search, problem.start.payload, Eigen::Vector3d::Zero(),
                                        problem.goal.payload, DistanceFieldRef<Esdf>(esdf));
    ASSERT_TRUE(seed.search.ok()) << problem.name << ": " << seed.search.message;
    EXPECT_TRUE(seed.used_fallback) << problem.name;
    expect_success(problem);
  }
}

// The staged guided fallback (PlannerParams::guided_first_expansions) on geb079's
// north_room trip, whose way goes round through a door off the straight line. The fine
// guided search alone needs about 14,500 expansions (125 children each); in stages the
// short fine stage gives up and the guided coarse stage finds the way, so the seed's
// primitives are the coarse grid's inputs. Skipped when the shared data folder is absent.
TEST(Planner, StagedGuidedFallbackFindsAFarDoorOnTheCoarseGrid) {
  if (!std::filesystem::exists(kSource + "/../shared/data/geb079.bt")) {
    GTEST_SKIP() << "no " << kSource << "/../shared/data/geb079.bt (shared data absent)";
  }
  const scenario::Scenario problem = scenario::load_scenario(kSource + "/config/scenarios/geb079/north_room.yaml");
  const scenario::World world(problem);
  const PlannerParams staged = config();
  PlannerParams single = config();
  single.guided_coarse_expansions = 0;
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, staged.esdf);
  const PlannerSettings settings = planner_settings(staged, vehicle::default_vehicle(), problem);
  const auto seed_with = [&](const PlannerParams& params) {
    return search_seed(params, settings.search, problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload,
                       DistanceFieldRef<Esdf>(esdf));
  };
  const SeedSearch by_stages = seed_with(staged), by_one = seed_with(single);
  ASSERT_TRUE(by_stages.search.ok()) << by_stages.search.message;
  ASSERT_TRUE(by_one.search.ok()) << by_one.search.message;
  std::printf("north_room: %d expansions in stages, %d in one fine guided search\n", by_stages.search.expansions,
              by_one.search.expansions);
  EXPECT_TRUE(by_stages.used_fallback);
  // Past the short fine stage, within the coarse one.
  EXPECT_GT(by_stages.search.expansions, staged.fallback_after_expansions + staged.guided_first_expansions);
  EXPECT_LE(by_stages.search.expansions,
            staged.fallback_after_expansions + staged.guided_first_expansions + staged.guided_coarse_expansions);
  EXPECT_GT(by_one.search.expansions, 2 * by_stages.search.expansions);
  // Coarse inputs: one axis at +-a or none (the fine grid also has +-a/2 and diagonals).
  const double a = settings.search.a_max;
  int primitives = 0;
  for (const CubicSegment& segment : by_stages.search.path.segments) {
    if (!segment.c3.isZero(0.0)) continue;  // the analytic shot to the goal
    ++primitives;
    const Eigen::Vector3d u = 2.0 * segment.c2;
    int nonzero = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(u[axis]) < 1e-9) continue;
      ++nonzero;
      EXPECT_NEAR(std::abs(u[axis]), a, 1e-9) << u.transpose();
    }
    EXPECT_LE(nonzero, 1) << u.transpose();
  }
  EXPECT_GT(primitives, 5);
  expect_success(problem);
}

void expect_failure(const scenario::Scenario& problem, const std::string& reason_prefix,
                    Backend backend = Backend::kLbfgs) {
  const scenario::World world(problem);
  Planner planner(world, vehicle::default_vehicle(), config());
  const PlanOutcome outcome = planner.plan(backend);
  EXPECT_EQ(outcome.exit_code, 3);
  EXPECT_EQ(outcome.file.status, "failed");
  EXPECT_EQ(outcome.file.reason.rfind(reason_prefix, 0), 0u) << outcome.file.reason;
  EXPECT_TRUE(outcome.file.trajectory.empty());
}

// A goal 1 to 3 mm from the start (a "hold here" request). Without the seed's shortest
// piece duration the optimiser started from a 40 ms shot and ended at 6000-18000 N of
// thrust ("optimiser did not reach feasibility"); with it the plan is a gentle move.
TEST(Planner, MillimetreMovesPlanAndPassTheCheck) {
  for (const double distance : {0.001, 0.003}) {
    scenario::Scenario s;
    s.name = "millimetre";
    s.bounds = {Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 3)};
    s.start.payload = Eigen::Vector3d(0, 0, 1.3);
    s.goal.payload = s.start.payload + Eigen::Vector3d(distance, 0, 0);
    expect_success(s);
    const scenario::World world(s);
    PlannerParams without = config();
    without.shortest_piece_duration = 0.0;
    EXPECT_NE(Planner(world, vehicle::default_vehicle(), without).plan().exit_code, 0) << "the floor is what makes this plan";
  }
}

// A wall across the room: straight ahead a slot 0.6 m high (the hanging system is 0.97 m
// and a_max 4 m/s^2 leans the cable 24 degrees at most), 3.5 m to the side a door, beyond
// the guide's 3 m margin round the start-goal line. Both used to fail: the payload-only
// guide led into the slot and 50,600 expansions found nothing. The hanging-system guide
// over the whole box leads through the door.
TEST(Planner, LowSlotAheadAndADoorBeyondTheGuideMarginPlansThroughTheDoor) {
  scenario::Scenario s;
  s.name = "slot-and-door";
  s.bounds = {Eigen::Vector3d(-1, -5, 0), Eigen::Vector3d(11, 5, 3)};
  s.start.payload = Eigen::Vector3d(1, 0, 1.2);
  s.goal.payload = Eigen::Vector3d(9, 0, 1.2);
  s.obstacles = {scenario::AxisAlignedBox{{4.9, -5, 0}, {5.1, 3, 1.0}},
                 scenario::AxisAlignedBox{{4.9, -5, 1.6}, {5.1, 3, 3}},
                 scenario::AxisAlignedBox{{4.9, 4, 0}, {5.1, 5, 3}}};
  expect_success(s);
  const scenario::World world(s);
  const PlanOutcome outcome = Planner(world, vehicle::default_vehicle(), config()).plan();
  const PayloadTrajectory& trajectory = outcome.file.trajectory;
  double crossing_y = -10.0;
  for (double t = 0.0; t <= trajectory.duration(); t += 0.005) {
    if (trajectory.position(t).x() >= 5.0) {
      crossing_y = trajectory.position(t).y();
      break;
    }
  }
  EXPECT_GT(crossing_y, 3.0);
  EXPECT_LT(crossing_y, 4.0);
}

TEST(Planner, GoalInsideAnObstacleFailsWithItsReason) {
  scenario::Scenario s = wall_with_gap();
  s.obstacles.push_back(scenario::AxisAlignedBox{{6.5, -1.5, 0.8}, {7.5, -0.5, 1.6}});
  expect_failure(s, "goal in an obstacle: the payload sphere touches obstacle 2 (box)");
}

TEST(Planner, StartInCollisionFailsWithItsReason) {
  scenario::Scenario s = wall_with_gap();
  // A shelf 0.4 m above the start payload: the cable and the quadrotor pass through it.
  s.obstacles.push_back(scenario::AxisAlignedBox{{-0.5, 0.5, 1.4}, {0.5, 1.5, 1.5}});
  expect_failure(s, "start in collision: the cable touches obstacle 2 (box)");
}

// Penalty weights far too small for feasibility: without retries the plan fails with the
// checker's first failure; with retries (weights x 10 each time) it succeeds.
std::vector<std::string> weak_penalties(int retries) {
  std::vector<std::string> overrides{"retries.count=" + std::to_string(retries), kNoTimeBudget};
  for (const char* term : {"collision", "thrust", "tilt", "speed", "acceleration", "cable_taut"}) {
    overrides.push_back(std::string("cost.") + term + ".weight=1.0");
  }
  return overrides;
}

TEST(Planner, WeakPenaltiesFailWithoutRetriesAndSucceedWithThem) {
  const scenario::World world(wall_with_gap());
  Planner once(world, vehicle::default_vehicle(), PlannerParams::from_file(kSource + "/config/planner.yaml", weak_penalties(0)));
  const PlanOutcome failed = once.plan();
  EXPECT_EQ(failed.exit_code, 3);
  EXPECT_EQ(failed.file.reason.rfind("optimiser did not reach feasibility: ", 0), 0u)
      << failed.file.reason;
  EXPECT_FALSE(failed.check.valid);
  ASSERT_FALSE(failed.check.failures.empty());
  EXPECT_NE(failed.file.reason.find(failed.check.failures.front()), std::string::npos);

  Planner retrying(world, vehicle::default_vehicle(), PlannerParams::from_file(kSource + "/config/planner.yaml", weak_penalties(5)));
  const PlanOutcome outcome = retrying.plan();
  EXPECT_EQ(outcome.exit_code, 0) << failures(outcome);
  EXPECT_TRUE(outcome.check.valid);
  EXPECT_GE(outcome.file.stats.at("retries"), 1.0);
}

// The offline backend solves the same problem from the same seed: its result
// passes the independent check, and the real-time cost (energy + time) is within
// a few percent of Ipopt's local optimum, never far below it (Ipopt's is a
// constrained optimum of the same objective; L-BFGS approaches it from penalties).
// A 4 m flight past a sphere just off the straight line: the Ipopt tests' scene.
scenario::Scenario sphere_beside_the_line() {
  scenario::Scenario s;
  s.name = "ipopt-agreement";
  s.bounds = {{-1.0, -2.0, 0.0}, {5.0, 2.0, 3.0}};
  s.start.payload = {0.0, 0.0, 1.0};
  s.goal.payload = {4.0, 0.5, 1.2};
  s.obstacles.push_back(scenario::Sphere{{2.0, 0.1, 1.1}, 0.35});
  return s;
}

TEST(Planner, IpoptBackendAgreesWithTheRealTimeOne) {
  const scenario::Scenario s = sphere_beside_the_line();
  const scenario::World world(s);
  // Both backends start from the same seed.
  Planner planner(world, vehicle::default_vehicle(), PlannerParams::from_file(kSource + "/config/planner.yaml", {kNoTimeBudget}));
  const PlanOutcome lbfgs = planner.plan(Backend::kLbfgs);
  const PlanOutcome ipopt = planner.plan(Backend::kIpopt);
  ASSERT_EQ(lbfgs.exit_code, 0) << lbfgs.file.reason;
  ASSERT_EQ(ipopt.exit_code, 0) << ipopt.file.reason;
  EXPECT_EQ(ipopt.file.backend, "ipopt");
  EXPECT_TRUE(ipopt.check.valid) << failures(ipopt);
  EXPECT_LT(ipopt.file.stats.at("max_violation"), 1e-6);
  EXPECT_EQ(ipopt.file.stats.at("converged"), 1.0);
  const double ratio = lbfgs.file.stats.at("objective") / ipopt.file.stats.at("objective");
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.1);
  EXPECT_LT((ipopt.file.trajectory.position(ipopt.file.trajectory.duration()) - s.goal.payload).norm(), 1e-6);
}

// ipopt.start = lbfgs: Ipopt starts from the real-time answer (a check of its local
// optimality). The outcome carries that answer's objective, and Ipopt converges from it to
// the local optimum it reaches from the front end's seed. (Not in fewer iterations: the
// answer sits inside the penalties' smoothing, outside Ipopt's hard constraints.)
TEST(Planner, IpoptFromTheLbfgsAnswerChecksItsLocalOptimality) {
  const scenario::World world(sphere_beside_the_line());
  const std::string config = kSource + "/config/planner.yaml";
  Planner planner(world, vehicle::default_vehicle(), PlannerParams::from_file(config, {kNoTimeBudget}));
  Planner checker(world, vehicle::default_vehicle(), PlannerParams::from_file(config, {"ipopt.start=lbfgs", kNoTimeBudget}));
  const PlanOutcome lbfgs = planner.plan(Backend::kLbfgs);
  const PlanOutcome from_seed = planner.plan(Backend::kIpopt);
  const PlanOutcome from_answer = checker.plan(Backend::kIpopt);
  ASSERT_EQ(lbfgs.exit_code, 0) << lbfgs.file.reason;
  ASSERT_EQ(from_seed.exit_code, 0) << from_seed.file.reason;
  ASSERT_EQ(from_answer.exit_code, 0) << from_answer.file.reason;
  EXPECT_TRUE(from_answer.check.valid) << failures(from_answer);
  EXPECT_EQ(from_answer.file.stats.at("converged"), 1.0);
  EXPECT_DOUBLE_EQ(from_answer.file.stats.at("lbfgs.objective"), lbfgs.file.stats.at("objective"));
  EXPECT_GT(from_answer.file.stats.at("lbfgs.time_ms"), 0.0);
  const double objective = from_answer.file.stats.at("objective");
  EXPECT_NEAR(objective, from_seed.file.stats.at("objective"), 1e-3 * objective);
}

// The scanned building (real data): every configured trip through its corridors and
// doors plans and passes the independent check against the scan's leaf cubes, including
// north_room and south_door, where the straight line leads into a wall and the fallback
// search follows the geodesic guide. Skipped when the shared data folder is absent.
TEST(Planner, Geb079TripsPlanThroughCorridorsAndDoors) {
  if (!std::filesystem::exists(kSource + "/../shared/data/geb079.bt")) {
    GTEST_SKIP() << "no " << kSource << "/../shared/data/geb079.bt (shared data absent)";
  }
  int trips = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/config/scenarios/geb079")) {
    if (entry.path().extension() != ".yaml") continue;
    ++trips;
    expect_success(scenario::load_scenario(entry.path().string()));
  }
  EXPECT_EQ(trips, 6);
}

}  // namespace
}  // namespace autotrans::planner

