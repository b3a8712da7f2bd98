#include "autotrans/planner/kinodynamic_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analytic_fields.hpp"

namespace autotrans::planner {
namespace {

KinodynamicPath two_primitives_and_shot() {
  KinodynamicPath path;
  const auto first = CubicSegment::constant_acceleration({0, 0, 1}, {0, 0, 0}, {2, 0, 0}, 0.5);
  const auto second = CubicSegment::constant_acceleration(first.position(0.5), first.velocity(0.5),
                                                          {0, 1, 0}, 0.5);
  path.segments = {first, second,
                   obvp_cubic_to_rest(second.position(0.5), second.velocity(0.5), {3, 1, 1}, 2.0)};
  return path;
}

TEST(KinodynamicPath, WaypointsCarryCumulativeTimesAndContinuousStates) {
  const KinodynamicPath path = two_primitives_and_shot();
  const auto waypoints = path.waypoints();
  ASSERT_EQ(waypoints.size(), 4u);
  EXPECT_DOUBLE_EQ(waypoints[1].time, 0.5);
  EXPECT_DOUBLE_EQ(waypoints[3].time, 3.0);
  EXPECT_DOUBLE_EQ(path.duration(), 3.0);
  // Waypoint 1 = end of the first primitive: x = a t^2 / 2 = 0.25, vx = 1.
  EXPECT_NEAR(waypoints[1].position.x(), 0.25, 1e-15);
  EXPECT_NEAR(waypoints[1].velocity.x(), 1.0, 1e-15);
  EXPECT_LT((waypoints[3].position - Eigen::Vector3d(3, 1, 1)).norm(), 1e-12);
  EXPECT_LT(waypoints[3].velocity.norm(), 1e-12);
  for (std::size_t i = 1; i < waypoints.size(); ++i) {  // path evaluation agrees at joints
    EXPECT_LT((path.position(waypoints[i].time) - waypoints[i].position).norm(), 1e-12);
    EXPECT_LT((path.velocity(waypoints[i].time) - waypoints[i].velocity).norm(), 1e-12);
  }
}

// Far from solids the density is 1 / free_duration everywhere: ceil(3.0 / 0.4) = 8 equal pieces.
TEST(KinodynamicPath, MincoSeedSamplesEqualPiecesOnThePath) {
  const KinodynamicPath path = two_primitives_and_shot();
  const WholeBodyBubbles bubbles(0.668, 0.12, 0.18, 0.05);
  test::AnalyticField far_away;
  far_away.add_box({100, 100, 100}, {101, 101, 101});
  const PieceAllocation equal{.near_duration = 0.4, .free_duration = 0.4, .near_clearance = 0.5,
                              .min_pieces = 1, .max_pieces = 40};
  const MincoSeed seed = allocate_minco_seed(path, equal, bubbles, 9.81, DistanceFieldRef(far_away));
  ASSERT_EQ(seed.durations.size(), 8);
  ASSERT_EQ(seed.intermediate_points.cols(), 7);
  EXPECT_NEAR(seed.durations.sum(), 3.0, 1e-12);
  EXPECT_NEAR(seed.durations(3), 0.375, 1e-12);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT((seed.intermediate_points.col(i) - path.position(0.375 * (i + 1))).norm(), 1e-11);
  }
  EXPECT_LT((seed.start_state.col(0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((seed.start_state.col(2) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((seed.end_state.col(0) - Eigen::Vector3d(3, 1, 1)).norm(), 1e-12);
  EXPECT_LT(seed.end_state.col(1).norm(), 1e-12);
  EXPECT_THROW((void)allocate_minco_seed(KinodynamicPath{}, equal, bubbles, 9.81, DistanceFieldRef(far_away)),
               std::invalid_argument);
}

// A 20 m pass at 2 m/s through a wall across x = 10 (0.2 m thick). The cable hangs
// (a = 0), so the worst surface clearance is the quadrotor sphere's, |x - 10| - 0.1 - r_Q,
// and the system is "near" (clearance < 1 m) for |x - 10| < 1.28 m: 1.28 s of the 10 s.
// Density 1/0.5 there and 1/2 elsewhere: N = 1.28 / 0.5 + 8.72 / 2 = 6.92, so 7 pieces.
TEST(KinodynamicPath, AllocatedPiecesAreShortNearSolidsAndLongInFreeSpace) {
  KinodynamicPath path;
  path.segments.push_back(CubicSegment::constant_acceleration({0, 0, 1}, {2, 0, 0}, {0, 0, 0}, 10.0));
  const WholeBodyBubbles bubbles(0.668, 0.12, 0.18, 0.05);
  test::AnalyticField wall;
  wall.add_box({9.9, -50, -50}, {10.1, 50, 50});
  const PieceAllocation allocation{.near_duration = 0.5, .free_duration = 2.0, .near_clearance = 1.0,
                                   .min_pieces = 1, .max_pieces = 40};
  const MincoSeed seed = allocate_minco_seed(path, allocation, bubbles, 9.81, DistanceFieldRef(wall));
  ASSERT_EQ(seed.durations.size(), 7);
  ASSERT_EQ(seed.intermediate_points.cols(), 6);
  EXPECT_NEAR(seed.durations.sum(), 10.0, 1e-12);
  const double near_begin = (10.0 - 1.28) / 2.0, near_end = (10.0 + 1.28) / 2.0;  // s
  double begin = 0.0;
  for (int k = 0; k < 7; ++k) {
    const double end = begin + seed.durations(k);
    const bool overlaps_near = end > near_begin && begin < near_end;
    // A piece gets at most one unit of density: <= 0.5 s if it lies inside the near
    // span, <= 2 s outside it (0.02 s sampling of the clearance allows 0.03 s).
    if (begin >= near_begin - 0.02 && end <= near_end + 0.02) {
      EXPECT_LE(seed.durations(k), 0.5 + 1e-9) << k;
    }
    EXPECT_LE(seed.durations(k), overlaps_near ? 2.0 : 2.0 + 1e-9) << k;
    EXPECT_GT(seed.durations(k), 0.4) << k;  // N / M = 0.989: every piece holds ~1 unit
    if (k > 0) {
      EXPECT_LT((seed.intermediate_points.col(k - 1) - path.position(begin)).norm(), 1e-12);
    }
    begin = end;
  }
  // The near span holds 1.28 / 0.5 = 2.56 units: at least two pieces start inside it.
  int starts_inside = 0;
  begin = 0.0;
  for (int k = 0; k < 7; ++k) {
    if (begin >= near_begin && begin <= near_end) ++starts_inside;
    begin += seed.durations(k);
  }
  EXPECT_GE(starts_inside, 2);
  EXPECT_LT((seed.end_state.col(0) - Eigen::Vector3d(20, 0, 1)).norm(), 1e-12);

  // Without solids nearby every piece is free: ceil(10 / 2) = 5 equal pieces.
  test::AnalyticField far_away;
  far_away.add_box({100, 100, 100}, {101, 101, 101});
  const MincoSeed free_seed = allocate_minco_seed(path, allocation, bubbles, 9.81, DistanceFieldRef(far_away));
  ASSERT_EQ(free_seed.durations.size(), 5);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(free_seed.durations(k), 2.0, 1e-9);
  // The clamp wins over the density.
  PieceAllocation clamped = allocation;
  clamped.min_pieces = clamped.max_pieces = 3;
  EXPECT_EQ(allocate_minco_seed(path, clamped, bubbles, 9.81, DistanceFieldRef(wall)).durations.size(), 3);
  clamped.free_duration = 0.1;  // below near_duration
  EXPECT_THROW((void)allocate_minco_seed(path, clamped, bubbles, 9.81, DistanceFieldRef(wall)), std::invalid_argument);
}

// The front end's shot for a 2 mm move at rest lasts (36 d^2 / lambda_T)^(1/4) = 0.062 s
// (double_integrator_obvp.hpp, lambda_T = 10). Two pieces of 0.031 s would be the seed;
// shortest_duration lengthens both to 0.25 s and leaves the point where the path has it.
TEST(KinodynamicPath, ShortestDurationLengthensOnlyTooShortPieces) {
  KinodynamicPath path;
  const Eigen::Vector3d start(0, 0, 1), goal(0.002, 0, 1);
  const double shot = std::pow(36.0 * (goal - start).squaredNorm() / 10.0, 0.25);
  path.segments.push_back(obvp_cubic_to_rest(start, Eigen::Vector3d::Zero(), goal, shot));
  const WholeBodyBubbles bubbles(0.668, 0.12, 0.18, 0.05);
  test::AnalyticField far_away;
  far_away.add_box({100, 100, 100}, {101, 101, 101});
  PieceAllocation allocation{.near_duration = 0.7, .free_duration = 2.0, .near_clearance = 0.5,
                             .min_pieces = 2, .max_pieces = 40};
  const MincoSeed unfloored = allocate_minco_seed(path, allocation, bubbles, 9.81, DistanceFieldRef(far_away));
  ASSERT_EQ(unfloored.durations.size(), 2);
  EXPECT_NEAR(unfloored.durations.sum(), shot, 1e-12);
  EXPECT_NEAR(shot, 0.0616, 1e-4);
  allocation.shortest_duration = 0.25;
  const MincoSeed floored = allocate_minco_seed(path, allocation, bubbles, 9.81, DistanceFieldRef(far_away));
  ASSERT_EQ(floored.durations.size(), 2);
  EXPECT_DOUBLE_EQ(floored.durations(0), 0.25);
  EXPECT_DOUBLE_EQ(floored.durations(1), 0.25);
  EXPECT_EQ(floored.intermediate_points, unfloored.intermediate_points);
  // Pieces already longer keep their durations exactly.
  KinodynamicPath long_path;
  long_path.segments.push_back(CubicSegment::constant_acceleration({0, 0, 1}, {2, 0, 0}, {0, 0, 0}, 10.0));
  const MincoSeed long_seed = allocate_minco_seed(long_path, allocation, bubbles, 9.81, DistanceFieldRef(far_away));
  EXPECT_NEAR(long_seed.durations.sum(), 10.0, 1e-12);
  allocation.shortest_duration = 0.8;  // above near_duration
  EXPECT_THROW((void)allocate_minco_seed(path, allocation, bubbles, 9.81, DistanceFieldRef(far_away)),
               std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
