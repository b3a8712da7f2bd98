// Mission files: what a correct file gives, and that every kind of bad input is refused
// with the file, the line and the key (../shared/specs/mission-v1.md).
#include "mission_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {
namespace {

namespace fs = std::filesystem;

class MissionFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mission_file_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write("scenario.yaml",
          "format: autotrans-scenario/1\nname: wall\nbounds:\n  min: [-1, -3, 0]\n  max: [12, 3, 4]\n"
          "start:\n  payload: [0, 0, 1]\ngoal:\n  payload: [10, 0, 1]\nobstacles:\n"
          "  - box: {min: [4, -3, 0], max: [4.3, 3, 4]}\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // The ConfigError text for a mission file with `text`, or "" when it reads.
  std::string error_of(const std::string& text) {
    try {
      read_mission_file(write("mission.yaml", text), AUTOTRANS_SOURCE_DIR "/config");
    } catch (const runtime::ConfigError& error) {
      return error.what();
    }
    return "";
  }
  fs::path dir_;
};

const std::string kGood =
    "format: autotrans-mission/1\nname: two goals\nscenario: scenario.yaml\nmap: unknown\ntime_limit_s: 60\n"
    "seed: 7\ndisturbances:\n  added_mass: 0.05\n  wind.mean_x: 3.0\narrival:\n  position_tolerance: 0.2\n"
    "goals:\n  - payload: [10.0, 1.0, 1.2]\n    yaw: 0.5\n    hold_s: 1.0\n  - payload: [1.0, -1.0, 1.0]\n";

TEST_F(MissionFileTest, ReadsEveryKeyOfTheSpec) {
  const Mission mission = read_mission_file(write("mission.yaml", kGood), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_EQ(mission.name, "two goals");
  EXPECT_EQ(mission.map, MapKnowledge::Unknown);
  EXPECT_TRUE(mission.lockstep);
  EXPECT_EQ(mission.time_limit_s, 60.0);
  ASSERT_TRUE(mission.seed);
  EXPECT_EQ(*mission.seed, 7u);
  ASSERT_EQ(mission.disturbances.size(), 2u);
  EXPECT_EQ(mission.disturbances[1].first, "wind.mean_x");
  EXPECT_EQ(mission.disturbances[1].second, "3.0");
  EXPECT_EQ(mission.arrival.position_tolerance, 0.2);
  EXPECT_EQ(mission.arrival.speed_tolerance, 0.2);  // the spec's default
  EXPECT_EQ(mission.arrival.hold_s, 0.5);
  ASSERT_EQ(mission.goals.size(), 2u);
  EXPECT_EQ(mission.goals[0].payload, Eigen::Vector3d(10.0, 1.0, 1.2));
  EXPECT_EQ(mission.goals[0].yaw, 0.5);
  EXPECT_EQ(mission.goals[0].hold_s, 1.0);
  EXPECT_EQ(mission.goals[1].line, 16);
  EXPECT_EQ(mission.scenario.name, "wall");
  EXPECT_GT(mission.vehicle.cable_length, 0.0);
}

TEST_F(MissionFileTest, WrittenMissionReadsBackTheSame) {
  const Mission mission = read_mission_file(write("mission.yaml", kGood), AUTOTRANS_SOURCE_DIR "/config");
  const Mission again = read_mission_file(write("again.yaml", mission_yaml(mission)), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_EQ(again.name, mission.name);
  EXPECT_EQ(again.disturbances, mission.disturbances);
  ASSERT_EQ(again.goals.size(), mission.goals.size());
  for (size_t k = 0; k < again.goals.size(); ++k) EXPECT_EQ(again.goals[k].payload, mission.goals[k].payload);
  EXPECT_EQ(again.arrival.position_tolerance, mission.arrival.position_tolerance);
}

// Each bad file names its line and key.
TEST_F(MissionFileTest, RefusesBadInputNamingLineAndKey) {
  auto replace = [](std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_EQ(error_of(kGood), "");
  EXPECT_NE(error_of(replace(kGood, "format: autotrans-mission/1", "format: autotrans-mission/2"))
                .find("mission.yaml:1: 'format': must be 'autotrans-mission/1'"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "seed: 7\n", "seed: 7\ncolour: red\n")).find("mission.yaml:7: 'colour': unknown field"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "scenario.yaml", "missing.yaml")).find("mission.yaml:3: 'scenario': cannot use"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "map: unknown", "map: partly")).find("mission.yaml:4: 'map': 'partly' is not one of"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "time_limit_s: 60", "time_limit_s: -1")).find("mission.yaml:5: 'time_limit_s'"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "wind.mean_x: 3.0", "wind.speed: 3.0")).find("mission.yaml:9:"), std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "added_mass: 0.05", "added_mass: heavy")).find("mission.yaml:8:"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "  position_tolerance: 0.2", "  tolerance: 0.2"))
                .find("mission.yaml:11: 'arrival.tolerance': unknown field"),
            std::string::npos);
  // A goal outside the bounds, one inside the wall, one malformed.
  EXPECT_NE(error_of(replace(kGood, "[10.0, 1.0, 1.2]", "[20.0, 1.0, 1.2]"))
                .find("mission.yaml:13: 'goals[0].payload': the payload at (20.00, 1.00, 1.20)"),
            std::string::npos);
  const std::string inside = error_of(replace(kGood, "[1.0, -1.0, 1.0]", "[4.15, 0.0, 1.0]"));
  EXPECT_NE(inside.find("mission.yaml:16: 'goals[1].payload': the payload at (4.15, 0.00, 1.00) is inside obstacle 0"),
            std::string::npos)
      << inside;
  EXPECT_NE(error_of(replace(kGood, "[1.0, -1.0, 1.0]", "[1.0, -1.0]")).find("'goals[1].payload': expected [x, y, z]"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kGood, "goals:\n  - payload: [10.0, 1.0, 1.2]\n    yaw: 0.5\n    hold_s: 1.0\n  - payload: "
                                    "[1.0, -1.0, 1.0]\n",
                             "goals: []\n"))
                .find("'goals': expected a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of("format: autotrans-mission/1\nname: [unclosed\n").find("YAML syntax error"), std::string::npos);
}

// Found by tests/fuzz (fuzz_mission): a key that is a list or a mapping made yaml-cpp throw
// BadConversion, which escaped as another exception than ConfigError.
TEST_F(MissionFileTest, AKeyThatIsAListOrAMappingIsAConfigError) {
  EXPECT_NE(error_of(kGood + "[a, b]: 1\n").find("mission.yaml:17:"), std::string::npos);
  auto with = [](const std::string& from, const std::string& to) {
    std::string text = kGood;
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_NE(error_of(with("  added_mass: 0.05\n", "  {added_mass: 1}: 0.05\n")).find("mission.yaml:8:"),
            std::string::npos);
}

// Found by tests/fuzz (fuzz_mission): "scenario: ." (a directory) threw std::ios_base::failure
// out of the scenario reader instead of a ConfigError naming the line.
TEST_F(MissionFileTest, AScenarioThatIsADirectoryIsAConfigError) {
  std::string text = kGood;
  text.replace(text.find("scenario.yaml"), 13, ".");
  EXPECT_NE(error_of(text).find("mission.yaml:3: 'scenario': cannot use"), std::string::npos) << error_of(text);
}

// respawn: on-failure is an extension (docs/missions.md): real time only, since in
// lockstep a lost member ends the run; it survives a write and read back.
TEST_F(MissionFileTest, RespawnOnlyInRealTime) {
  const std::string realtime = kGood + "clock: realtime\nrespawn: on-failure\n";
  const Mission mission = read_mission_file(write("mission.yaml", realtime), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_TRUE(mission.respawn);
  EXPECT_FALSE(mission.lockstep);
  const Mission again = read_mission_file(write("again.yaml", mission_yaml(mission)), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_TRUE(again.respawn);
  EXPECT_FALSE(read_mission_file(write("never.yaml", kGood + "respawn: never\n"), AUTOTRANS_SOURCE_DIR "/config").respawn);
  const std::string in_lockstep = error_of(kGood + "respawn: on-failure\n");
  EXPECT_NE(in_lockstep.find(":17"), std::string::npos) << in_lockstep;
  EXPECT_NE(in_lockstep.find("respawn"), std::string::npos) << in_lockstep;
  EXPECT_NE(in_lockstep.find("needs clock: realtime"), std::string::npos) << in_lockstep;
  EXPECT_NE(error_of(kGood + "clock: realtime\nrespawn: always\n").find("not one of: never, on-failure"), std::string::npos);
}

// security: true is an extension (docs/security.md); it survives a write and read back.
TEST_F(MissionFileTest, SecuritySwitch) {
  const Mission mission =
      read_mission_file(write("mission.yaml", kGood + "clock: realtime\nsecurity: true\n"), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_TRUE(mission.security);
  const Mission again = read_mission_file(write("again.yaml", mission_yaml(mission)), AUTOTRANS_SOURCE_DIR "/config");
  EXPECT_TRUE(again.security);
  EXPECT_FALSE(read_mission_file(write("plain.yaml", kGood), AUTOTRANS_SOURCE_DIR "/config").security);
  const std::string bad = error_of(kGood + "security: on\n");
  EXPECT_NE(bad.find(":17"), std::string::npos) << bad;
  EXPECT_NE(bad.find("expected true or false"), std::string::npos) << bad;
  const std::string in_lockstep = error_of(kGood + "security: true\n");
  EXPECT_NE(in_lockstep.find("needs clock: realtime"), std::string::npos) << in_lockstep;
}

}  // namespace
}  // namespace autotrans::cli
