#include "autotrans/runtime/message_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>

using autotrans::runtime::ConfigError;
using autotrans::runtime::from_yaml;
using autotrans::runtime::to_yaml;
namespace msg = autotrans::msg;

TEST(MessageYaml, TrajectoryRoundTripIsExact) {
  msg::Trajectory trajectory;
  trajectory.header().stamp_ns(1234567890123456789LL);
  trajectory.header().seq(42);
  trajectory.status(msg::PLAN_FAILED);
  trajectory.reason("goal \"inside\" an obstacle");
  msg::TrajectoryPiece piece;
  piece.duration(0.1 + 0.2);  // not representable exactly in decimal
  piece.degree(7);
  for (int i = 0; i < 24; ++i) piece.coeffs().push_back(std::pow(-1.0, i) / (i + 3.0));
  trajectory.pieces().push_back(piece);
  trajectory.pieces().push_back(piece);

  msg::Trajectory back;
  from_yaml(to_yaml(trajectory), "test", back);
  EXPECT_EQ(back.header().stamp_ns(), trajectory.header().stamp_ns());
  EXPECT_EQ(back.status(), msg::PLAN_FAILED);
  EXPECT_EQ(back.reason(), trajectory.reason());
  ASSERT_EQ(back.pieces().size(), 2u);
  EXPECT_EQ(back.pieces()[1].duration(), piece.duration());
  EXPECT_EQ(back.pieces()[1].coeffs(), piece.coeffs());  // bit-exact doubles
  EXPECT_EQ(to_yaml(back), to_yaml(trajectory));
}

TEST(MessageYaml, PartialYamlKeepsOtherFields) {
  msg::MotorCommand command;
  command.rotor_speeds({1, 2, 3, 4});
  from_yaml("header: {frame_id: body}\n", "test", command);
  EXPECT_EQ(command.header().frame_id(), "body");
  EXPECT_EQ(command.rotor_speeds()[2], 3.0);
  from_yaml("rotor_speeds: [10, 20, 30, 40.5]", "test", command);
  EXPECT_EQ(command.rotor_speeds()[3], 40.5);
}

TEST(MessageYaml, ErrorsNameFieldAndLine) {
  msg::VehicleState state;
  try {
    from_yaml("quad_position: {x: 1}\npayload_velocity:\n  w: 3\n", "cmdline", state);
    FAIL() << "unknown field accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.key(), "payload_velocity.w");
    EXPECT_EQ(error.line(), 3);
    EXPECT_EQ(error.file(), "cmdline");
  }
  msg::MotorCommand command;
  EXPECT_THROW(from_yaml("rotor_speeds: [1, 2, 3]", "t", command), ConfigError);
  msg::Heartbeat heartbeat;
  EXPECT_THROW(from_yaml("state: PARTICIPANT_FLYING", "t", heartbeat), ConfigError);
  EXPECT_THROW(from_yaml("pid: -1", "t", heartbeat), ConfigError);
  from_yaml("state: PARTICIPANT_DEGRADED", "t", heartbeat);
  EXPECT_EQ(heartbeat.state(), msg::PARTICIPANT_DEGRADED);
}

// Found by tests/fuzz (fuzz_message_yaml): a string with control characters was written
// raw inside the quotes; a line break read back as a space, others were lost.
TEST(MessageYaml, ControlCharactersInStringsRoundTrip) {
  msg::Heartbeat heartbeat;
  heartbeat.detail(std::string("line one\nline two\ttab\r\x01 \"q\" \\ end\x7f", 34) + std::string(1, '\0') + "after");
  heartbeat.participant("uav0/\x1b[31mred");
  msg::Heartbeat back;
  from_yaml(to_yaml(heartbeat), "test", back);
  EXPECT_EQ(back.detail(), heartbeat.detail());
  EXPECT_EQ(back.participant(), heartbeat.participant());
}

// Found by tests/fuzz (fuzz_message_yaml): a field name that is a list or a mapping made
// yaml-cpp throw BadConversion, which escaped as another exception than ConfigError.
TEST(MessageYaml, AFieldNameThatIsAListOrAMappingIsAConfigError) {
  msg::Goal goal;
  EXPECT_THROW(from_yaml("[x]: 1\n", "cmdline", goal), ConfigError);
  msg::Trajectory trajectory;
  try {
    from_yaml("header:\n  stamp_ns: 0\n  {frame: 1}: [0, 0.5]\n", "cmdline", trajectory);
    FAIL() << "a mapping as a field name accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.key(), "header");
    EXPECT_EQ(error.line(), 3);
  }
}

// header.frame_id is a bounded string<63>: 63 bytes are kept, 64 are refused with the
// field path and the length, never cut short.
TEST(MessageYaml, BoundedFrameIdIsRefusedWhenTooLong) {
  msg::VehicleState state;
  const std::string longest(63, 'f');
  from_yaml("header: {frame_id: " + longest + "}\n", "test", state);
  EXPECT_EQ(state.header().frame_id().to_string(), longest);
  try {
    from_yaml("header: {frame_id: " + longest + "g}\n", "state.yaml", state);
    FAIL() << "a 64-byte frame_id was accepted";
  } catch (const ConfigError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("at most 63 bytes, got 64"), std::string::npos) << text;
    EXPECT_EQ(error.key(), "header.frame_id");
  }
  EXPECT_EQ(state.header().frame_id().to_string(), longest);  // unchanged by the refusal
}
