#include <gtest/gtest.h>

#include "autotrans/planner/participant_params.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::planner {
namespace {

const std::string kFile = std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner_participant.yaml";

TEST(ParticipantParams, ConfigFileRepeatsTheDefaults) {
  const ParticipantParams file = ParticipantParams::from_file(kFile, {});
  const ParticipantParams defaults;
  EXPECT_EQ(file.drift_threshold, defaults.drift_threshold);
  EXPECT_EQ(file.replan_period, defaults.replan_period);
  EXPECT_EQ(file.look_ahead, defaults.look_ahead);
  EXPECT_EQ(file.collision_clearance, defaults.collision_clearance);
  EXPECT_EQ(file.goal_clearance, defaults.goal_clearance);
  EXPECT_EQ(file.bounds_min, defaults.bounds_min);
  EXPECT_EQ(file.bounds_max, defaults.bounds_max);
  EXPECT_EQ(file.map_margin, defaults.map_margin);
  EXPECT_EQ(file.map_clearance, defaults.map_clearance);
  EXPECT_EQ(file.goal_memory_s, defaults.goal_memory_s);
  EXPECT_EQ(file.goal_file, defaults.goal_file);
}

TEST(ParticipantParams, OverridesAndErrorsNameTheKey) {
  EXPECT_EQ(ParticipantParams::from_file(kFile, {"drift_threshold=1.25"}).drift_threshold, 1.25);
  try {
    (void)ParticipantParams::from_file(kFile, {"look_ahead=-1"});
    FAIL() << "negative look_ahead accepted";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.key(), "look_ahead");
  }
  try {
    (void)ParticipantParams::from_file(kFile, {"drift=1"});
    FAIL() << "unknown key accepted";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.key(), "drift");
  }
  EXPECT_THROW((void)ParticipantParams::from_file(kFile, {"bounds.min.x=20"}), runtime::ConfigError);
  ParticipantParams p;
  p.replan_period = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("ParticipantParams.replan_period"), std::string::npos);
  }
}

}  // namespace
}  // namespace autotrans::planner
