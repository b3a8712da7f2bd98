#include "autotrans/planner/kinodynamic_path.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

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

TEST(KinodynamicPath, MincoSeedSamplesEqualPiecesOnThePath) {
  const KinodynamicPath path = two_primitives_and_shot();
  const int pieces = piece_count_for_duration(path, 0.4);
  EXPECT_EQ(pieces, 8);  // ceil(3.0 / 0.4)
  const MincoSeed seed = resample_for_minco(path, pieces);
  ASSERT_EQ(seed.durations.size(), 8);
  ASSERT_EQ(seed.intermediate_points.cols(), 7);
  EXPECT_NEAR(seed.durations.sum(), 3.0, 1e-12);
  EXPECT_NEAR(seed.durations(3), 0.375, 1e-15);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT((seed.intermediate_points.col(i) - path.position(0.375 * (i + 1))).norm(), 1e-12);
  }
  EXPECT_LT((seed.start_state.col(0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((seed.start_state.col(2) - Eigen::Vector3d(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((seed.end_state.col(0) - Eigen::Vector3d(3, 1, 1)).norm(), 1e-12);
  EXPECT_LT(seed.end_state.col(1).norm(), 1e-12);
  EXPECT_THROW((void)resample_for_minco(path, 0), std::invalid_argument);
  EXPECT_THROW((void)resample_for_minco(KinodynamicPath{}, 3), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
