// Planning from a moving start, trajectory clearance in an ESDF, goal rejection.
#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/planner/replan.hpp"
#include "autotrans/planner/scenario_families.hpp"

namespace autotrans::planner {
namespace {

scenario::Scenario room(std::vector<scenario::Obstacle> obstacles = {}) {
  scenario::Scenario s;
  s.name = "room";
  s.bounds = {Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 4)};
  s.start.payload = Eigen::Vector3d(0, 0, 1);
  s.goal.payload = Eigen::Vector3d(2, 0, 1);
  s.obstacles = std::move(obstacles);
  return s;
}

scenario::Obstacle box(Eigen::Vector3d lo, Eigen::Vector3d hi) { return scenario::AxisAlignedBox{lo, hi}; }

// The result starts in the head state (x_L and three derivatives) and ends at the goal at rest.
void expect_continues_and_settles(const ReplanResult& result, const ReplanRequest& request) {
  ASSERT_TRUE(result.ok()) << result.file.reason;
  const BoundaryState start = state_at(result.file.trajectory, 0.0);
  for (int order = 0; order < 4; ++order)
    EXPECT_LT((start.col(order) - request.head.col(order)).norm(), 1e-6) << "derivative " << order;
  const double end = result.file.trajectory.duration();
  EXPECT_LT((result.file.trajectory.position(end) - request.goal).norm(), 0.05);
  EXPECT_LT(result.file.trajectory.derivative(end, 1).norm(), 0.05);
  EXPECT_EQ(result.file.trajectory.degree(), 7);
}

TEST(PlanFromState, ContinuesTheHeadStateAndEndsAtTheGoalAtRest) {
  const scenario::World world(room({box({1.0, 1.0, 0.0}, {1.5, 2.0, 4.0})}));
  const PlannerParams params;
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, params.esdf);
  ReplanRequest request;
  request.head.col(0) << 0.0, 0.0, 1.0;
  request.head.col(1) << 0.6, 0.2, 0.0;
  request.head.col(2) << 0.3, -0.2, 0.1;
  request.head.col(3) << 0.5, 0.0, 0.2;
  request.goal << 2.5, 0.5, 1.2;
  const ReplanResult result = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  expect_continues_and_settles(result, request);
  EXPECT_GE(result.min_clearance, 0.0);
}

// A replan a couple of millimetres before the goal while still moving (the state a flown
// gap trajectory has 0.8 s before its end): it used to fail at thousands of newtons of
// thrust from a 60 ms seed.
TEST(PlanFromState, MovingHeadMillimetresFromTheGoalSettlesThere) {
  const scenario::World world(room());
  const PlannerParams params = PlannerParams::from_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml", {"search.time_budget_ms=0"});
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, params.esdf);
  ReplanRequest request;
  request.goal << 2.0, 0.0, 1.3;
  request.head.col(0) = request.goal - Eigen::Vector3d(0.002, 0.0, 0.0);
  request.head.col(1) << 0.035, 0.02, 0.044;
  request.head.col(2) << -0.198, -0.053, -0.131;
  request.head.col(3) << 0.791, 0.044, 0.167;
  const ReplanResult result = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  expect_continues_and_settles(result, request);
  EXPECT_GE(result.file.trajectory.duration(), 0.5);  // two pieces of at least 0.25 s
}

// "Hold here": the goal is where the payload already rests.
TEST(PlanFromState, GoalAtTheRestingHeadIsAHold) {
  const scenario::World world(room());
  const PlannerParams params = PlannerParams::from_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml", {"search.time_budget_ms=0"});
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, params.esdf);
  ReplanRequest request;
  request.goal << 1.0, -1.0, 1.3;
  request.head.col(0) = request.goal;
  const ReplanResult result = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  expect_continues_and_settles(result, request);
  const PayloadTrajectory& hold = result.file.trajectory;
  for (double t = 0.0; t <= hold.duration(); t += 0.01) EXPECT_LT((hold.position(t) - request.goal).norm(), 1e-6);
}

// Replanning along a flown gap-family trajectory with it as the continuation: before, in
// and after the swing through the slot the replan continues it. From the state 6.5 s in
// (quadrotor in the slot, payload below and behind it, |a_L| 6.2 m/s^2) the search's seed
// led to "a body comes 0.202 m into a solid" after every retry.
TEST(PlanFromState, ContinuationCarriesASwingThroughTheSlot) {
  const scenario::Scenario problem = generate_scenario(ScenarioFamily::kGap, 1, 0);
  const scenario::World world(problem);
  const PlannerParams params = PlannerParams::from_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml", {"search.time_budget_ms=0"});
  const PlanOutcome flown = Planner(world, vehicle::default_vehicle(), params).plan();
  ASSERT_EQ(flown.exit_code, 0) << flown.file.reason;
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, params.esdf);
  for (const double t : {2.0, 5.5, 6.5, 7.0}) {
    ReplanRequest request;
    request.head = state_at(flown.file.trajectory, t);
    request.goal = problem.goal.payload;
    request.continuation = &flown.file.trajectory;
    request.continuation_time = t;
    const ReplanResult result = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
    expect_continues_and_settles(result, request);
    EXPECT_EQ(result.file.stats.at("seed"), 1.0) << t;
    EXPECT_GE(result.min_clearance, 0.0) << t;
  }
}

TEST(PlanFromState, GoalBehindAClosedWallFailsWithAReason) {
  // A wall across the whole room between start and goal.
  const scenario::World world(room({box({1.0, -5.0, 0.0}, {1.2, 5.0, 4.0})}));
  const PlannerParams params = PlannerParams::from_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml",
                                                        {"search.max_expansions=2000", "search.time_budget_ms=0"});
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, params.esdf);
  ReplanRequest request;
  request.head.col(0) << 0.0, 0.0, 1.0;
  request.goal << 2.5, 0.0, 1.0;
  const ReplanResult result = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.file.reason.find("no path from the current state"), std::string::npos) << result.file.reason;
}

// Map mode: the check's world holds only the bounds and the field holds the solids, so
// the field clearance a result must keep (request.min_field_clearance) decides. A pillar
// beside the way: accepted at 0 (and its field clearance reported), refused with a
// reason naming both figures when more is asked than any way past it keeps.
TEST(PlanFromState, MapModeResultsKeepTheRequiredFieldClearance) {
  const scenario::World solids(room({box({0.8, 0.3, 0.0}, {1.2, 0.8, 4.0})}));
  scenario::Scenario bounds_only = room();
  const scenario::World world(bounds_only);
  const PlannerParams params;
  const Esdf esdf(solids, solids.scenario().bounds.min, solids.scenario().bounds.max, params.esdf);
  ReplanRequest request;
  request.head.col(0) << 0.0, 0.0, 1.0;
  request.goal << 2.0, 0.0, 1.0;
  const ReplanResult free_to_touch = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  ASSERT_TRUE(free_to_touch.ok()) << free_to_touch.file.reason;
  EXPECT_GE(free_to_touch.min_clearance, 0.0);
  EXPECT_LT(free_to_touch.min_clearance, 0.5);  // it passes the pillar

  request.min_field_clearance = 1.0;
  const ReplanResult refused = plan_from_state(request, world, esdf, vehicle::default_vehicle(), params);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.file.reason.find("(1.000 m required)"), std::string::npos) << refused.file.reason;

  request.min_field_clearance = std::nan("");
  EXPECT_NE(plan_from_state(request, world, esdf, vehicle::default_vehicle(), params).file.reason.find("min_field_clearance"), std::string::npos);
}

// x_L(t) = (t, 0, 1) for t in [0, 2] as one degree-5 piece.
PayloadTrajectory straight_line() {
  PolynomialPiece piece;
  piece.duration = 2.0;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 6);
  piece.coefficients(0, 1) = 1.0;
  piece.coefficients(2, 0) = 1.0;
  return PayloadTrajectory({piece});
}

TEST(MinSurfaceClearance, SeesAWallAcrossThePathAndNothingAfterIt) {
  const scenario::World world(room({box({1.0, -5.0, 0.0}, {1.2, 5.0, 4.0})}));
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, EsdfParams{});
  const PayloadTrajectory line = straight_line();
  EXPECT_LT(min_surface_clearance(line, esdf, vehicle::default_vehicle(), 0.0), -0.1);  // the payload passes through it
  // From t = 1.9 (x = 1.9) the quadrotor sphere (r 0.18) is 0.52 m from the wall's face at 1.2.
  EXPECT_NEAR(min_surface_clearance(line, esdf, vehicle::default_vehicle(), 1.9), 0.52, 0.21);  // ESDF bound 2.1 h
  EXPECT_TRUE(std::isinf(min_surface_clearance(line, esdf, vehicle::default_vehicle(), 2.5)));
}

TEST(GoalRejection, NamesObstacleAndBoundsAndAcceptsAFreeGoal) {
  const scenario::World world(room({box({1.0, 1.0, 0.0}, {2.0, 2.0, 4.0})}));
  const Esdf esdf(world, world.scenario().bounds.min, world.scenario().bounds.max, EsdfParams{});
  const scenario::Bounds& bounds = world.scenario().bounds;
  const auto inside = goal_rejection({1.5, 1.5, 1.0}, bounds, esdf, vehicle::default_vehicle(), 0.1);
  ASSERT_TRUE(inside);
  EXPECT_NE(inside->find("inside an obstacle"), std::string::npos) << *inside;
  const auto outside = goal_rejection({6.0, 0.0, 1.0}, bounds, esdf, vehicle::default_vehicle(), 0.1);
  ASSERT_TRUE(outside);
  EXPECT_NE(outside->find("outside the bounds"), std::string::npos) << *outside;
  EXPECT_FALSE(goal_rejection({-2.0, -2.0, 1.0}, bounds, esdf, vehicle::default_vehicle(), 0.1));
  // 0.12 m payload radius: a goal 0.1 m above the floor is outside.
  EXPECT_TRUE(goal_rejection({-2.0, -2.0, 0.1}, bounds, esdf, vehicle::default_vehicle(), 0.1));
}

}  // namespace
}  // namespace autotrans::planner

namespace autotrans::planner {
namespace {

// The stop after a failed replan in front of a solid: from 2 m/s, at rest 1 m further on
// after 1 s (2 m/s^2), moving forward only, its peak deceleration bounded.
TEST(BrakingTrajectory, StopsStraightOnWithinItsDistance) {
  BoundaryState head = BoundaryState::Zero();
  head.col(0) << 3.0, -1.0, 1.2;
  head.col(1) << 2.0, 0.0, 0.0;
  head.col(2) << 0.5, 0.0, 0.0;  // still speeding up when the stop begins
  const PayloadTrajectory stop = braking_trajectory(head, 2.0, 0.5);
  EXPECT_NEAR(stop.duration(), 1.0, 1e-12);
  EXPECT_LT((stop.position(0.0) - head.col(0)).norm(), 1e-9);
  EXPECT_LT((stop.derivative(0.0, 1) - head.col(1)).norm(), 1e-9);
  EXPECT_LT((stop.derivative(0.0, 2) - head.col(2)).norm(), 1e-9);
  EXPECT_LT((stop.position(1.0) - Eigen::Vector3d(4.0, -1.0, 1.2)).norm(), 1e-9);
  EXPECT_LT(stop.derivative(1.0, 1).norm(), 1e-9);
  EXPECT_LT(stop.derivative(1.0, 2).norm(), 1e-9);
  double peak = 0.0, x = stop.position(0.0).x();
  for (int k = 1; k <= 1000; ++k) {
    const double t = 1e-3 * k;
    EXPECT_GE(stop.position(t).x(), x - 1e-12) << "t = " << t;  // never back
    x = stop.position(t).x();
    peak = std::max(peak, stop.derivative(t, 2).norm());
  }
  std::printf("braking from 2 m/s: peak deceleration %.2f m/s^2\n", peak);
  EXPECT_LT(peak, 5.0);
  // A slow vehicle still gets min_duration; a bad argument is refused.
  head.col(1) << 0.1, 0.0, 0.0;
  EXPECT_NEAR(braking_trajectory(head, 2.0, 0.5).duration(), 0.5, 1e-12);
  EXPECT_THROW(braking_trajectory(head, 0.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
