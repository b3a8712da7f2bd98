// The runtime's side of DDS-Security: which identity a participant runs as, that a
// missing file is named before anything starts, and the reading of a permissions
// document that decides whether a participant keeps its heartbeat.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "autotrans/runtime/node.hpp"

namespace autotrans::runtime {
namespace {

namespace fs = std::filesystem;

class SecurityOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("AUTOTRANS_CONFIG_DIR", AUTOTRANS_SOURCE_DIR "/config", 1);
    dir_ = fs::temp_directory_path() / ("security_options_test_" + std::to_string(::getpid()));
    for (const char* identity : {"planner", "observer"}) fs::create_directories(dir_ / "identities" / identity);
    for (const char* file : {"ca.cert.pem", "governance.p7s"}) std::ofstream(dir_ / file) << "x";
    for (const char* identity : {"planner", "observer"})
      for (const char* file : {"cert.pem", "key.pem", "permissions.p7s"})
        std::ofstream(dir_ / "identities" / identity / file) << "x";
  }
  void TearDown() override {
    fs::remove_all(dir_);
    for (const char* variable : {"AUTOTRANS_SECURITY", "AUTOTRANS_SECURITY_DIR", "AUTOTRANS_IDENTITY"}) unsetenv(variable);
  }
  // The ConfigError's key, or "" when the options were accepted.
  std::string refused_key(std::vector<std::string> args, const std::string& default_identity = "") {
    try {
      node_options_from_args("planner", args, default_identity);
    } catch (const ConfigError& error) {
      return error.key();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(SecurityOptions, IdentityIsTheNameUnlessToldOtherwise) {
  std::vector<std::string> args = {"--security", "--security-dir", dir_.string()};
  NodeOptions options = node_options_from_args("planner", args);
  EXPECT_TRUE(options.security);
  EXPECT_EQ(options.identity, "planner");
  EXPECT_EQ(options.security_dir, dir_.string());
  EXPECT_TRUE(args.empty());
  std::vector<std::string> tool = {"--security", "--security-dir", dir_.string()};
  EXPECT_EQ(node_options_from_args("topic-echo", tool, "observer").identity, "observer");
  setenv("AUTOTRANS_SECURITY", "true", 1);
  setenv("AUTOTRANS_SECURITY_DIR", dir_.c_str(), 1);
  setenv("AUTOTRANS_IDENTITY", "observer", 1);
  std::vector<std::string> none;
  EXPECT_EQ(node_options_from_args("planner", none).identity, "observer");
}

TEST_F(SecurityOptions, MissingPiecesAreNamedBeforeAnythingStarts) {
  EXPECT_EQ(refused_key({"--security"}), "security_dir");
  EXPECT_EQ(refused_key({"--security", "--security-dir", (dir_ / "nowhere").string()}), "security_dir");
  EXPECT_EQ(refused_key({"--security", "--security-dir", dir_.string(), "--identity", "indi"}), "identity");
  fs::remove(dir_ / "identities" / "planner" / "key.pem");
  EXPECT_EQ(refused_key({"--security", "--security-dir", dir_.string()}), "identity");
  try {
    security_files(dir_.string(), "indi");
    ADD_FAILURE() << "an unknown identity was accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("there are: "), std::string::npos) << error.what();
  }
  // Off, nothing is looked at.
  EXPECT_EQ(refused_key({"--security-dir", (dir_ / "nowhere").string()}), "");
}

TEST_F(SecurityOptions, GrantsAreReadFromTheirOwnBlocksOnly) {
  const fs::path file = dir_ / "permissions.xml";
  std::ofstream(file) << "<grant><allow_rule><publish><topics><topic>*/motor_command</topic><topic>health</topic>"
                         "</topics></publish><subscribe><topics><topic>clock</topic></topics></subscribe>"
                         "</allow_rule><default>DENY</default></grant>";
  EXPECT_TRUE(grants(file.string(), GrantAction::Publish, "health"));
  EXPECT_TRUE(grants(file.string(), GrantAction::Publish, "uav2/motor_command"));
  EXPECT_FALSE(grants(file.string(), GrantAction::Publish, "clock"));  // subscribe only
  EXPECT_FALSE(grants(file.string(), GrantAction::Publish, "uav0/goal"));
  EXPECT_TRUE(grants(file.string(), GrantAction::Subscribe, "clock"));
  EXPECT_FALSE(grants(file.string(), GrantAction::Subscribe, "health"));  // publish only
  std::ofstream(file) << "<grant><allow_rule><subscribe><topics><topic>*</topic></topics></subscribe>"
                         "</allow_rule></grant>";
  EXPECT_FALSE(grants(file.string(), GrantAction::Publish, "health"));
  EXPECT_TRUE(grants(file.string(), GrantAction::Subscribe, "uav0/state"));
  EXPECT_FALSE(grants((dir_ / "absent.xml").string(), GrantAction::Publish, "health"));
}

}  // namespace
}  // namespace autotrans::runtime
