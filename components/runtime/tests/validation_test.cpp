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
