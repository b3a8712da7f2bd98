#include "launch_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "autotrans/runtime/params.hpp"
#include "autotrans/runtime/shutdown.hpp"

using autotrans::cli::read_launch_file;
using autotrans::cli::Respawn;
using autotrans::cli::RespawnBackoff;
using autotrans::runtime::ConfigError;

namespace {

std::string write_launch(const std::string& text) {
  char name[] = "/tmp/autotrans_launch_XXXXXX";
  const int fd = mkstemp(name);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

ConfigError error_of(const std::string& text) {
  const std::string path = write_launch(text);
  try {
    read_launch_file(path, "/nonexistent");
  } catch (const ConfigError& error) {
    std::remove(path.c_str());
    return error;
  }
  std::remove(path.c_str());
  ADD_FAILURE() << "accepted:\n" << text;
  return ConfigError("", 0, "", "");
}

}  // namespace

TEST(LaunchFile, ReadsParticipants) {
  const std::string path = write_launch(
      "format: autotrans-launch/1\nvehicle: uav2\ndomain: 7\nparticipants:\n"
      "  - name: a\n    exec: sh\n    args: [-c, 'sleep 1']\n    respawn: on-failure\n    max_respawns: 2\n"
      "  - name: b\n    exec: /bin/true\n    required: false\n    env: {X: '1'}\n");
  const auto launch = read_launch_file(path, "/nonexistent");
  std::remove(path.c_str());
  EXPECT_EQ(launch.vehicle, "uav2");
  EXPECT_EQ(launch.domain_id, 7);
  ASSERT_EQ(launch.participants.size(), 2u);
  EXPECT_EQ(launch.participants[0].args, (std::vector<std::string>{"-c", "sleep 1"}));
  EXPECT_EQ(launch.participants[0].respawn, Respawn::OnFailure);
  EXPECT_EQ(launch.participants[0].max_respawns, 2);
  EXPECT_NE(launch.participants[0].exec.find("/sh"), std::string::npos);  // found on PATH
  EXPECT_FALSE(launch.participants[1].required);
  EXPECT_EQ(launch.participants[1].env.at("X"), "1");
}

TEST(LaunchFile, ErrorsNameParticipantFieldAndLine) {
  const std::string head = "format: autotrans-launch/1\nparticipants:\n";
  ConfigError e = error_of(head + "  - name: nmpc\n    exec: /bin/true\n    respwan: always\n");
  EXPECT_EQ(e.key(), "participant 'nmpc'.respwan");
  EXPECT_EQ(e.line(), 5);
  e = error_of(head + "  - name: nmpc\n    exec: /no/such/program\n");
  EXPECT_EQ(e.key(), "participant 'nmpc'.exec");
  e = error_of(head + "  - name: x\n    exec: /bin/true\n    respawn: sometimes\n");
  EXPECT_EQ(e.key(), "participant 'x'.respawn");
  e = error_of(head + "  - exec: /bin/true\n");
  EXPECT_EQ(e.key(), "participants[0].name");
  e = error_of(head + "  - name: x\n    exec: /bin/true\n  - name: x\n    exec: /bin/true\n");
  EXPECT_EQ(e.key(), "participant 'x'.name");
  e = error_of(head + "  - name: x\n    exec: /bin/true\n    max_respawns: -3\n");
  EXPECT_EQ(e.key(), "participant 'x'.max_respawns");
  e = error_of("format: autotrans-launch/2\nparticipants: []\n");
  EXPECT_EQ(e.key(), "format");
  e = error_of(head + "  - name: x\n    exec: /bin/true\n    params: [missing.yaml]\n");
  EXPECT_EQ(e.key(), "participant 'x'.params");
}

// Found by tests/fuzz (fuzz_launch): a key that is a list or a mapping made yaml-cpp throw
// BadConversion, which escaped as another exception than ConfigError.
TEST(LaunchFile, AKeyThatIsAListOrAMappingIsAConfigError) {
  const std::string head = "format: autotrans-launch/1\n";
  const std::string tail = "participants:\n  - name: a\n    exec: /bin/true\n";
  EXPECT_EQ(error_of(head + "[a, b]: 1\n" + tail).line(), 2);
  EXPECT_EQ(error_of(head + tail + "    {k: 1}: 2\n").line(), 5);
  EXPECT_EQ(error_of(head + tail + "    env: {[X]: '1'}\n").line(), 5);
}

// Found by tests/fuzz (fuzz_mission): a directory opens, then reading it threw
// std::ios_base::failure, which escaped as another exception than ConfigError.
TEST(LaunchFile, ADirectoryIsAConfigError) {
  EXPECT_THROW(read_launch_file(::testing::TempDir(), "/nonexistent"), ConfigError);
}

// security: true|false for every participant; security_dir relative to the file.
TEST(LaunchFile, SecuritySwitch) {
  const std::string path = write_launch(
      "format: autotrans-launch/1\nsecurity: true\nsecurity_dir: keys\nparticipants:\n  - name: a\n    exec: /bin/true\n");
  const auto launch = read_launch_file(path, "/nonexistent");
  std::remove(path.c_str());
  ASSERT_TRUE(launch.security.has_value());
  EXPECT_TRUE(*launch.security);
  EXPECT_EQ(launch.security_dir, "/tmp/keys");
  const std::string head = "format: autotrans-launch/1\n";
  const std::string tail = "participants:\n  - name: a\n    exec: /bin/true\n";
  ConfigError e = error_of(head + "security: yes please\n" + tail);
  EXPECT_EQ(e.key(), "security");
  EXPECT_EQ(e.line(), 2);
  e = error_of(head + "security_dir: keys\n" + tail);  // without security: true
  EXPECT_EQ(e.key(), "security_dir");
  e = error_of(head + "securty: true\n" + tail);
  EXPECT_EQ(e.key(), "securty");
}

TEST(RespawnBackoff, ZeroDelayStartsAtTheFloorAndDoublesToTheCeiling) {
  RespawnBackoff backoff;
  std::vector<double> waits;
  for (int i = 0; i < 7; ++i) waits.push_back(backoff.next_delay_s(0.0, 0.01));
  EXPECT_EQ(waits, (std::vector<double>{0.5, 1, 2, 4, 8, 8, 8}));
}

TEST(RespawnBackoff, AStableRunStartsOver) {
  RespawnBackoff backoff;
  for (int i = 0; i < 5; ++i) backoff.next_delay_s(1.0, 2.0);
  EXPECT_EQ(backoff.next_delay_s(1.0, 9.9), 8);  // still within kStable_s
  EXPECT_EQ(backoff.next_delay_s(1.0, RespawnBackoff::kStable_s), 1);
  EXPECT_EQ(backoff.next_delay_s(1.0, 0.1), 1);
  EXPECT_EQ(backoff.next_delay_s(1.0, 0.1), 2);
}

TEST(RespawnBackoff, ALongerConfiguredDelayIsKept) {
  RespawnBackoff backoff;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(backoff.next_delay_s(30.0, 0.0), 30);
  RespawnBackoff three;
  EXPECT_EQ(three.next_delay_s(3.0, 0.0), 3);
  EXPECT_EQ(three.next_delay_s(3.0, 0.0), 6);
  EXPECT_EQ(three.next_delay_s(3.0, 0.0), 8);
}

// Each in a forked child (death tests): signal dispositions are per process.
// A participant whose launcher dies gets SIGHUP, once per launcher thread that ends.
TEST(ShutdownSignals, HangUpsAskToStopAndNeverExitAtOnce) {
  EXPECT_EXIT(
      {
        autotrans::runtime::install_shutdown_handlers();
        raise(SIGHUP);
        raise(SIGHUP);
        raise(SIGHUP);
        std::exit(autotrans::runtime::shutdown_requested() && autotrans::runtime::shutdown_signals() == 0 ? 0 : 1);
      },
      testing::ExitedWithCode(0), "");
}

TEST(ShutdownSignals, ASecondSignalExitsAParticipantAtOnce) {
  EXPECT_EXIT(
      {
        autotrans::runtime::install_shutdown_handlers();
        raise(SIGHUP);
        raise(SIGINT);
        raise(SIGTERM);
        std::exit(0);
      },
      testing::ExitedWithCode(128 + SIGTERM), "");
}

TEST(ShutdownSignals, TheLauncherCountsFurtherSignalsAndStays) {
  EXPECT_EXIT(
      {
        autotrans::runtime::set_second_signal(autotrans::runtime::SecondSignal::Count);
        autotrans::runtime::install_shutdown_handlers();  // as a Node does later: keeps Count
        raise(SIGINT);
        raise(SIGINT);
        raise(SIGTERM);
        std::exit(autotrans::runtime::shutdown_signals() == 3 && autotrans::runtime::shutdown_requested() ? 0 : 1);
      },
      testing::ExitedWithCode(0), "");
}
