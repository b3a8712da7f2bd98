#include "autotrans/runtime/validation.hpp"

#include <gtest/gtest.h>

#include <limits>

using autotrans::runtime::finite_error;
using autotrans::runtime::validation_error;
namespace msg = autotrans::msg;

namespace {

msg::VehicleState valid_state() {
  msg::VehicleState state;
  state.quad_attitude().w(1.0);
  state.cable_direction().z(-1.0);
  return state;
}

}  // namespace

TEST(Validation, ValidStatePasses) { EXPECT_FALSE(validation_error(valid_state())); }

TEST(Validation, NonFiniteFieldIsNamed) {
  auto state = valid_state();
  state.payload_velocity().y(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(finite_error(state).value_or(""), "payload_velocity.y");
  state = valid_state();
  state.quad_body_rates().z(std::numeric_limits<double>::infinity());
  EXPECT_EQ(validation_error(state).value_or(""), "non-finite quad_body_rates.z");
}

TEST(Validation, NonFiniteInsideSequences) {
  msg::Trajectory trajectory;
  msg::TrajectoryPiece piece;
  piece.duration(1.0);
  piece.degree(5);
  piece.coeffs().assign(18, 0.0);
  trajectory.pieces().push_back(piece);
  piece.coeffs()[7] = -std::numeric_limits<double>::infinity();
  trajectory.pieces().push_back(piece);
  EXPECT_EQ(finite_error(trajectory).value_or(""), "pieces[1].coeffs[7]");
  msg::PointCloud cloud;
  cloud.points_xyz({1.f, 2.f, std::numeric_limits<float>::quiet_NaN()});
  EXPECT_EQ(finite_error(cloud).value_or(""), "points_xyz[2]");
}

TEST(Validation, Ranges) {
  auto state = valid_state();
  state.quad_attitude().w(0.9);
  EXPECT_TRUE(validation_error(state));
  state = valid_state();
  state.cable_direction().z(-1.0005);  // within tolerance
  EXPECT_FALSE(validation_error(state));

  msg::MotorCommand command;
  command.rotor_speeds({100, 100, -1, 100});
  EXPECT_EQ(validation_error(command).value_or(""), "rotor_speeds[2] is negative");

  msg::Trajectory trajectory;
  msg::TrajectoryPiece piece;
  piece.duration(1.0);
  piece.degree(7);
  piece.coeffs().assign(23, 0.0);
  trajectory.pieces().push_back(piece);
  EXPECT_TRUE(validation_error(trajectory));
  trajectory.pieces()[0].coeffs().push_back(0.0);
  EXPECT_FALSE(validation_error(trajectory));
  trajectory.pieces()[0].duration(0.0);
  EXPECT_TRUE(validation_error(trajectory));

  msg::PointCloud cloud;
  cloud.sensor_attitude().w(1.0);
  cloud.max_range(10.f);
  cloud.points_xyz({1.f, 2.f});
  EXPECT_TRUE(validation_error(cloud));
  cloud.points_xyz().push_back(3.f);
  EXPECT_FALSE(validation_error(cloud));
}

namespace {

// An OctoMap binary stream as octomap::OcTree::writeBinary writes it: the header, then
// 2 bytes per inner node (here the root: no children, so the root is one leaf).
std::vector<uint8_t> octomap_stream(const std::string& header) {
  std::string text = "# Octomap OcTree binary file\n" + header + "data\n";
  std::vector<uint8_t> bytes(text.begin(), text.end());
  bytes.push_back(0);
  bytes.push_back(0);
  return bytes;
}

msg::MapUpdate map_update(const std::vector<uint8_t>& blob, double resolution) {
  msg::MapUpdate update;
  update.version(2);
  update.base_version(1);
  update.full(false);
  update.resolution(resolution);
  update.octomap_binary(blob);
  return update;
}

}  // namespace

// The map blob's OctoMap header is checked against the message before any reader parses
// it: its kind, its node count against the bytes that can hold them, its resolution.
TEST(Validation, MapUpdateHeaderAgainstTheMessage) {
  const auto good = octomap_stream("id OcTree\nsize 1\nres 0.1\n");
  EXPECT_EQ(good.size(), 61u);  // the hostile incremental update of issue 20 has this shape
  EXPECT_FALSE(validation_error(map_update(good, 0.1)));
  EXPECT_EQ(validation_error(map_update(good, 0.2)).value_or(""),
            "octomap_binary: resolution 0.100000 m, the message says 0.200000 m");
  EXPECT_EQ(validation_error(map_update(octomap_stream("id ColorOcTree\nsize 1\nres 0.1\n"), 0.1)).value_or(""),
            "octomap_binary: id is 'ColorOcTree', expected OcTree");
  EXPECT_EQ(validation_error(map_update(octomap_stream("id OcTree\nsize 100\nres 0.1\n"), 0.1)).value_or(""),
            "octomap_binary: header says 100 nodes, 2 data bytes hold at most 9");
  EXPECT_EQ(validation_error(map_update({}, 0.1)).value_or(""), "octomap_binary is empty");
  EXPECT_TRUE(validation_error(map_update(std::vector<uint8_t>(2000, 'x'), 0.1)));  // no header
  EXPECT_TRUE(validation_error(map_update(good, 1e-6)));                            // resolution out of range
  EXPECT_TRUE(validation_error(map_update(good, 100.0)));
}

// Enum values outside the contract, trajectories beyond the size limits, goals beyond
// the position limit: refused on receive.
TEST(Validation, EnumsSizesAndGoalRanges) {
  msg::Trajectory trajectory;
  trajectory.status(static_cast<msg::PlanOutcome>(7));
  EXPECT_EQ(validation_error(trajectory).value_or(""), "status is 7, not a value of the contract (0 .. 1)");
  trajectory.status(msg::PLAN_FAILED);
  EXPECT_FALSE(validation_error(trajectory));
  msg::TrajectoryPiece piece;
  piece.duration(1.0);
  piece.degree(7);
  piece.coeffs().assign(24, 0.0);
  trajectory.pieces().assign(1001, piece);
  EXPECT_EQ(validation_error(trajectory).value_or(""), "pieces has 1001 pieces, more than 1000");
  trajectory.pieces().assign(2, piece);
  EXPECT_FALSE(validation_error(trajectory));
  trajectory.pieces()[1].degree(9);
  trajectory.pieces()[1].coeffs().assign(30, 0.0);
  EXPECT_EQ(validation_error(trajectory).value_or(""), "pieces[1].degree differs from pieces[0].degree");
  trajectory.pieces().assign(1, piece);
  trajectory.pieces()[0].degree(200);
  trajectory.pieces()[0].coeffs().assign(603, 0.0);
  EXPECT_EQ(validation_error(trajectory).value_or(""), "pieces[0].degree 200 is above 15");

  msg::PlannerStatus status;
  status.state(msg::PLANNER_GOAL_REJECTED);
  EXPECT_FALSE(validation_error(status));
  status.state(static_cast<msg::PlannerState>(5));
  EXPECT_TRUE(validation_error(status));
  msg::Heartbeat heartbeat;
  heartbeat.state(static_cast<msg::ParticipantState>(-1));
  EXPECT_TRUE(validation_error(heartbeat));
  heartbeat.state(msg::PARTICIPANT_STOPPING);
  EXPECT_FALSE(validation_error(heartbeat));

  msg::Goal goal;
  goal.payload_position().x(9999.0);
  EXPECT_FALSE(validation_error(goal));
  goal.payload_position().z(-1e5);
  EXPECT_EQ(validation_error(goal).value_or(""), "payload_position has a coordinate beyond 10000.000000 m");
}
