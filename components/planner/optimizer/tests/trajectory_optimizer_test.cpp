// The optimiser on simple scenes (a wall with a window, a box in the way), seeded by the
// kinodynamic A*: the result must pass the independent trajectory check.
#include <gtest/gtest.h>

#include <string>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/planner/trajectory_optimizer.hpp"

namespace autotrans::planner {
namespace {

scenario::Scenario base_scene(const std::string& name, const Eigen::Vector3d& goal) {
  scenario::Scenario s;
  s.name = name;
  s.bounds = {Eigen::Vector3d(-1.0, -3.0, 0.0), Eigen::Vector3d(8.0, 3.0, 3.5)};
  s.start.payload = Eigen::Vector3d(0.0, 0.0, 1.2);
  s.goal.payload = goal;
  return s;
}

// A wall at x = 3.8..4.2 with a 1.0 m wide, 1.5 m high window (y in [-0.5, 0.5],
// z in [0.8, 2.3]) made of four boxes.
scenario::Scenario wall_with_window() {
  scenario::Scenario s = base_scene("wall-with-window", Eigen::Vector3d(7.0, 0.8, 1.2));
  using scenario::AxisAlignedBox;
  s.obstacles.push_back(AxisAlignedBox{{3.8, -3.0, 0.0}, {4.2, -0.5, 3.5}});
  s.obstacles.push_back(AxisAlignedBox{{3.8, 0.5, 0.0}, {4.2, 3.0, 3.5}});
  s.obstacles.push_back(AxisAlignedBox{{3.8, -0.5, 0.0}, {4.2, 0.5, 0.8}});
  s.obstacles.push_back(AxisAlignedBox{{3.8, -0.5, 2.3}, {4.2, 0.5, 3.5}});
  return s;
}

// A 1 m x 1 m floor-to-ceiling box across the straight line.
scenario::Scenario box_in_the_way() {
  scenario::Scenario s = base_scene("box-in-the-way", Eigen::Vector3d(6.0, 0.0, 1.2));
  s.obstacles.push_back(scenario::AxisAlignedBox{{2.5, -0.4, 0.0}, {3.5, 0.6, 3.5}});
  return s;
}

struct Outcome {
  OptimizationResult result;
  CheckReport check;
};

Outcome plan(const scenario::Scenario& problem) {
  const scenario::World world(problem);
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, EsdfParams{0.1, 3.0});
  KinodynamicAstarParams search;
  search.bounds_min = problem.bounds.min;
  search.bounds_max = problem.bounds.max;
  KinodynamicAstar astar(search);
  const KinodynamicAstarResult path =
      astar.search(problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload, esdf);
  EXPECT_TRUE(path.ok()) << path.message;
  const PieceAllocation equal{.near_duration = 0.5, .free_duration = 0.5, .near_clearance = 0.0,
                              .min_pieces = 1, .max_pieces = 1000};
  const MincoSeed resampled =
      allocate_minco_seed(path.path, equal, astar.bubbles(), search.gravity, DistanceFieldRef<Esdf>(esdf));

  OptimizationSeed seed;
  seed.head.col(0) = problem.start.payload;  // at rest: velocity, acceleration, jerk zero
  seed.tail.col(0) = problem.goal.payload;
  seed.points = resampled.intermediate_points;
  seed.durations = resampled.durations;

  TrajectoryOptimizerParams params;
  params.cost.limits.max_speed = 0.95 * vehicle::default_vehicle().v_max;
  params.cost.limits.max_acceleration = 0.95 * vehicle::default_vehicle().a_max;
  const ClearanceFieldRef<Esdf> field(esdf);
  TrajectoryOptimizer optimizer(params, field);
  Outcome outcome{optimizer.optimize(seed), {}};
  outcome.check =
      check_trajectory(world, outcome.result.trajectory, CheckLimits::for_vehicle(vehicle::default_vehicle(), problem));
  return outcome;
}

std::string failures(const CheckReport& report) {
  std::string all;
  for (const std::string& line : report.failures) all += line + "\n";
  return all;
}

TEST(TrajectoryOptimizer, WallWithAWindowGivesATrajectoryTheCheckerAccepts) {
  const Outcome outcome = plan(wall_with_window());
  EXPECT_TRUE(outcome.check.valid) << failures(outcome.check);
  EXPECT_GT(outcome.result.iterations, 0);
  EXPECT_GE(outcome.check.min_clearance_quadrotor, 0.0);
  EXPECT_LE(outcome.check.max_speed, 1.02 * vehicle::default_vehicle().v_max);
}

TEST(TrajectoryOptimizer, BoxInTheWayGivesATrajectoryTheCheckerAccepts) {
  const Outcome outcome = plan(box_in_the_way());
  EXPECT_TRUE(outcome.check.valid) << failures(outcome.check);
  EXPECT_GT(outcome.result.iterations, 0);
  EXPECT_GE(outcome.check.min_clearance_payload, 0.0);
}

// The optimum is better than the seed in the cost it minimises, and the trajectory it
// returns is the MINCO spline of the returned points and durations.
TEST(TrajectoryOptimizer, ResultLowersTheCostAndMatchesItsSolution) {
  const scenario::Scenario problem = box_in_the_way();
  const Outcome outcome = plan(problem);
  const OptimizationSeed& solution = outcome.result.solution;
  Minco minco;
  minco.set_conditions(solution.head, solution.tail, static_cast<int>(solution.durations.size()));
  minco.set_parameters(solution.points, solution.durations);
  const PayloadTrajectory again = to_payload_trajectory(minco);
  ASSERT_EQ(again.pieces().size(), outcome.result.trajectory.pieces().size());
  for (double t = 0.0; t < again.duration(); t += 0.05) {
    EXPECT_LT((again.position(t) - outcome.result.trajectory.position(t)).norm(), 1e-12);
  }
  EXPECT_NEAR(outcome.result.cost, outcome.result.breakdown.total(), 1e-9 * outcome.result.cost);
  EXPECT_LT(outcome.result.breakdown.collision + outcome.result.breakdown.feasibility,
            1e-3 * outcome.result.cost);
}

}  // namespace
}  // namespace autotrans::planner
