#include "autotrans/runtime/params.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "autotrans/runtime/node.hpp"

using autotrans::runtime::ConfigError;
using autotrans::runtime::Params;
using autotrans::runtime::ParamSchema;

namespace {

ParamSchema schema() {
  ParamSchema s;
  s.number("rate_hz", 100.0, 1.0, 1000.0, "loop rate")
      .integer("horizon", 20, 1, 200, "steps")
      .boolean("enabled", true, "on")
      .text("mode", "fast", {"fast", "slow"}, "mode")
      .number("lockstep.timeout_s", 1.0, 0.0, 10.0, "timeout");
  return s;
}

std::string write_temp(const std::string& text) {
  char name[] = "/tmp/autotrans_params_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

ConfigError load_error(const std::string& text) {
  const std::string path = write_temp(text);
  Params params(schema());
  try {
    params.load_file(path);
  } catch (const ConfigError& error) {
    std::remove(path.c_str());
    return error;
  }
  std::remove(path.c_str());
  ADD_FAILURE() << "no error for:\n" << text;
  return ConfigError("", 0, "", "");
}

}  // namespace

TEST(Params, DefaultsThenFileThenSet) {
  const std::string path = write_temp("rate_hz: 250\nlockstep:\n  timeout_s: 2.5\nmode: slow\n");
  Params params(schema());
  EXPECT_EQ(params.number("rate_hz"), 100.0);
  params.load_file(path);
  EXPECT_EQ(params.number("rate_hz"), 250.0);
  EXPECT_EQ(params.number("lockstep.timeout_s"), 2.5);
  EXPECT_EQ(params.text("mode"), "slow");
  EXPECT_EQ(params.integer("horizon"), 20);
  EXPECT_EQ(params.origin("rate_hz"), path + ":1");
  params.set_from_string("horizon=40", "--set");
  EXPECT_EQ(params.integer("horizon"), 40);
  EXPECT_EQ(params.origin("horizon"), "--set");
  std::remove(path.c_str());
}

TEST(Params, UnknownKeyNamesLineAndSuggests) {
  const ConfigError error = load_error("rate_hz: 10\n\nhorizn: 30\n");
  EXPECT_EQ(error.line(), 3);
  EXPECT_EQ(error.key(), "horizn");
  EXPECT_NE(std::string(error.what()).find("did you mean 'horizon'"), std::string::npos) << error.what();
}

TEST(Params, UnknownNestedKey) {
  const ConfigError error = load_error("lockstep:\n  timeout: 3\n");
  EXPECT_EQ(error.line(), 2);
  EXPECT_EQ(error.key(), "lockstep.timeout");
}

TEST(Params, WrongTypeAndRange) {
  EXPECT_EQ(load_error("rate_hz: fast\n").key(), "rate_hz");
  EXPECT_EQ(load_error("horizon: 2.5\n").key(), "horizon");
  EXPECT_EQ(load_error("enabled: yes please\n").key(), "enabled");
  EXPECT_EQ(load_error("mode: medium\n").key(), "mode");
  const ConfigError range = load_error("rate_hz: 5000\n");
  EXPECT_NE(std::string(range.what()).find("outside [1, 1000]"), std::string::npos) << range.what();
  EXPECT_EQ(load_error("rate_hz: .nan\n").key(), "rate_hz");
}

// Found by tests/fuzz: a key that is a list or a mapping made yaml-cpp throw BadConversion,
// which escaped as another exception than ConfigError (a tool's exit 1, not 2).
TEST(Params, AKeyThatIsAListOrAMappingIsAConfigError) {
  EXPECT_EQ(load_error("rate_hz: 10\n[a, b]: 1\n").line(), 2);
  const ConfigError nested = load_error("lockstep:\n  {x: 1}: 2\n");
  EXPECT_EQ(nested.line(), 2);
  EXPECT_EQ(nested.key(), "lockstep");
}

// Found by tests/fuzz (fuzz_mission): a directory opens, then reading it threw
// std::ios_base::failure, which escaped as another exception than ConfigError.
TEST(Params, ADirectoryIsAConfigError) {
  Params params(schema());
  EXPECT_THROW(params.load_file(::testing::TempDir()), ConfigError);
}

TEST(Params, SyntaxErrorHasLine) {
  const ConfigError error = load_error("rate_hz: 10\nhorizon: [1, 2\n");
  EXPECT_GE(error.line(), 2);
}

TEST(Params, RuntimeConfigOfTheRepositoryLoads) {
  Params params(autotrans::runtime::runtime_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/runtime.yaml");
  EXPECT_EQ(params.text("vehicle"), "uav0");
}

TEST(Params, NodeOptionsPrecedence) {
  setenv("AUTOTRANS_CONFIG_DIR", (std::string(AUTOTRANS_SOURCE_DIR) + "/config").c_str(), 1);
  setenv("AUTOTRANS_VEHICLE", "uav7", 1);
  std::vector<std::string> args = {"--domain", "12", "positional", "--clock", "sim", "--lockstep"};
  const auto options = autotrans::runtime::node_options_from_args("test", args);
  EXPECT_EQ(options.vehicle, "uav7");
  EXPECT_EQ(options.domain_id, 12);
  EXPECT_TRUE(options.lockstep);
  EXPECT_EQ(args, std::vector<std::string>{"positional"});
  std::vector<std::string> bad = {"--lockstep"};
  EXPECT_THROW(autotrans::runtime::node_options_from_args("test", bad), ConfigError);  // lockstep without sim clock
  unsetenv("AUTOTRANS_VEHICLE");
}

TEST(Params, InjectedLossNeedsUdpAndNamesTheKey) {
  setenv("AUTOTRANS_CONFIG_DIR", (std::string(AUTOTRANS_SOURCE_DIR) + "/config").c_str(), 1);
  setenv("AUTOTRANS_INJECTED_LOSS_PERCENT", "20", 1);
  std::vector<std::string> shm = {};
  try {
    autotrans::runtime::node_options_from_args("test", shm);
    ADD_FAILURE() << "loss injection over shared memory was accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("injected_loss_percent"), std::string::npos) << error.what();
  }
  setenv("AUTOTRANS_TRANSPORT", "udp", 1);
  std::vector<std::string> udp = {};
  const auto options = autotrans::runtime::node_options_from_args("test", udp);
  EXPECT_EQ(options.transport, "udp");
  EXPECT_EQ(options.injected_loss_percent, 20);
  setenv("AUTOTRANS_INJECTED_LOSS_PERCENT", "101", 1);
  std::vector<std::string> too_much = {};
  EXPECT_THROW(autotrans::runtime::node_options_from_args("test", too_much), ConfigError);
  unsetenv("AUTOTRANS_INJECTED_LOSS_PERCENT");
  unsetenv("AUTOTRANS_TRANSPORT");
}
