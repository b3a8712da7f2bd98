// The geodesic guide against distances known in closed form: open space, a wall with
// one door, a goal walled in, a wall thinner than a cell.
#include "autotrans/planner/geodesic_guide.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analytic_fields.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

GeodesicGuideParams params() { return {.resolution = 0.25, .margin = 0.0, .min_clearance = 0.12, .body = {}}; }

// Far from every solid the guide is the straight-line distance, overestimated by the
// 26-neighbour grid (at most 8 %) and its rounding, plus at most a cell.
TEST(GeodesicGuide, OpenSpaceIsNearlyTheStraightLine) {
  test::AnalyticField field;
  field.add_box({100, 100, 100}, {101, 101, 101});
  GeodesicGuide guide;
  guide.build(DistanceFieldRef(field), {0, -3, 0}, {10, 3, 3}, {9, 1, 1.5}, params());
  EXPECT_EQ(guide.reachable_cells(), guide.size().prod());
  for (const Vector3d& p : {Vector3d(1, -2, 0.5), Vector3d(0.3, 2.2, 2.8), Vector3d(8.9, 1.1, 1.4)}) {
    const double straight = (p - Vector3d(9, 1, 1.5)).norm();
    EXPECT_GE(guide.distance(p), straight - 0.25 * std::sqrt(3.0)) << p.transpose();
    EXPECT_LE(guide.distance(p), 1.09 * straight + 0.25 * std::sqrt(3.0)) << p.transpose();
  }
  EXPECT_EQ(guide.distance({20, 0, 1}), std::numeric_limits<double>::infinity());  // outside
}

// A wall across x = 5 with a door at y in [3, 4]: from (1, 0) to (9, 0) the shortest way
// goes round the door's near jamb, keeping min_clearance, about 2 * |(4, 3 - 0.12 ... )|.
TEST(GeodesicGuide, WallWithADoorIsGoneRound) {
  test::AnalyticField field;
  field.add_box({4.9, -5, -1}, {5.1, 3, 4});
  field.add_box({4.9, 4, -1}, {5.1, 5, 4});
  GeodesicGuide guide;
  guide.build(DistanceFieldRef(field), {0, -5, 1}, {10, 5, 2}, {9, 0, 1.5}, params());
  // Round the jamb at (5, 3): two legs of |(4, 3)| = 5 m at least, straight 8 m.
  const double distance = guide.distance({1, 0, 1.5});
  EXPECT_GE(distance, 10.0 - 0.3);
  EXPECT_LE(distance, 1.09 * 10.5 + 0.5);
  // Behind the wall near the goal: straight.
  EXPECT_NEAR(guide.distance({7, 0, 1.5}), 2.0, 0.3);
}

TEST(GeodesicGuide, WalledInGoalAndThinWallsAreUnreachable) {
  test::AnalyticField field;
  // A 0.05 m wall (much thinner than a 0.25 m cell) across the whole box at x = 5.
  field.add_box({4.975, -10, -10}, {5.025, 10, 10});
  GeodesicGuide guide;
  guide.build(DistanceFieldRef(field), {0, -2, 0}, {10, 2, 2}, {9, 0, 1}, params());
  EXPECT_EQ(guide.distance({1, 0, 1}), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(guide.distance({8, 0, 1}), 1.0, 0.3);
  EXPECT_LT(guide.reachable_cells(), guide.size().prod() / 2 + guide.size().y() * guide.size().z());
  // A goal inside a solid: nothing is reachable.
  guide.build(DistanceFieldRef(field), {0, -2, 0}, {10, 2, 2}, {5, 0, 1}, params());
  EXPECT_EQ(guide.reachable_cells(), 0);
  EXPECT_EQ(guide.distance({8, 0, 1}), std::numeric_limits<double>::infinity());
}

// A wall across x = 5 with two ways through: a slot 0.6 m high (z 1.0 to 1.6) straight
// ahead, and a full-height door at y in [3, 4]. The payload sphere fits the slot; the
// hanging system (payload, cable, quadrotor stacked 0.67 m) does not, so as the body it
// goes round by the door. use_single_point gives back the payload-only distances exactly.
TEST(GeodesicGuide, HangingBodyGoesRoundASlotThePayloadAloneFits) {
  test::AnalyticField field;
  field.add_box({4.9, -5, -1}, {5.1, 3, 1.0});
  field.add_box({4.9, -5, 1.6}, {5.1, 3, 5});
  field.add_box({4.9, 4, -1}, {5.1, 5, 5});
  const Vector3d start(1, 0, 1.3), goal(9, 0, 1.3);
  GeodesicGuide payload_only;
  payload_only.build(DistanceFieldRef(field), {0, -5, 0.5}, {10, 5, 3.5}, goal, params());
  EXPECT_LE(payload_only.distance(start), 1.09 * 8.0 + 0.5);  // through the slot
  GeodesicGuideParams hanging = params();
  hanging.body = {{0.0, 0.12}, {0.25, 0.05}, {0.5, 0.05}, {0.75, 0.18}};
  GeodesicGuide guide;
  guide.build(DistanceFieldRef(field), {0, -5, 0.5}, {10, 5, 3.5}, goal, hanging);
  EXPECT_GE(guide.distance(start), 10.0 - 0.3);  // round the door's jamb at (5, 3)
  EXPECT_LE(guide.distance(start), 1.09 * 10.5 + 0.5);
  // The quadrotor point of a cell 0.3 m below the slot's top sits in the wall above it.
  EXPECT_EQ(guide.distance({5.0, 0.0, 1.3}), std::numeric_limits<double>::infinity());
  guide.use_single_point(0.12);
  for (const Vector3d& p : {start, Vector3d(5.0, 0.0, 1.3), Vector3d(7, -2, 2.5)}) {
    EXPECT_EQ(guide.distance(p), payload_only.distance(p)) << p.transpose();
  }
  EXPECT_EQ(guide.reachable_cells(), payload_only.reachable_cells());
}

TEST(GeodesicGuide, InvalidInputIsRefusedWithTheField) {
  test::AnalyticField field;
  GeodesicGuide guide;
  GeodesicGuideParams bad = params();
  bad.resolution = 0.0;
  try {
    guide.build(DistanceFieldRef(field), {0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, bad);
    FAIL() << "resolution 0 accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("GeodesicGuideParams.resolution"), std::string::npos);
  }
  EXPECT_THROW(guide.build(DistanceFieldRef(field), {0, 0, 0}, {-1, 1, 1}, {0, 0, 0}, params()),
               std::invalid_argument);
  EXPECT_THROW(guide.build(DistanceFieldRef(field), {0, 0, 0}, {1e6, 1e6, 1e6}, {0, 0, 0}, params()),
               std::invalid_argument);
  GeodesicGuideParams bad_body = params();
  bad_body.body = {{0.0, -0.1}};
  EXPECT_THROW(guide.build(DistanceFieldRef(field), {0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, bad_body),
               std::invalid_argument);
  EXPECT_THROW(guide.use_single_point(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
