#include "launch_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "autotrans/runtime/params.hpp"

using autotrans::cli::read_launch_file;
using autotrans::cli::Respawn;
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
