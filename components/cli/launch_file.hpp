// Launch descriptions, format `autotrans-launch/1` (docs/launch.md): which
// participants to start, with which arguments, parameter files, environment and
// respawn policy. Parsing is strict: an unknown or malformed field is a ConfigError
// naming the participant, the field and the line.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace autotrans::cli {

enum class Respawn { Never, OnFailure, Always };

struct LaunchParticipant {
  std::string name;
  std::string exec;                       // resolved path of the executable
  std::vector<std::string> args;
  std::vector<std::string> params;        // parameter files, each passed as --params FILE
  std::map<std::string, std::string> env;
  Respawn respawn = Respawn::Never;
  double respawn_delay_s = 1.0;
  int max_respawns = 3;
  bool required = true;                   // its death (after respawns) stops the launch with an error
  int line = 0;
};

struct LaunchDescription {
  std::string path;
  std::string vehicle;                    // empty: each participant's default
  int domain_id = -1;                     // -1: each participant's default
  // security: true|false (docs/security.md): every participant, and the launcher, secured
  // or not; unset: each participant's runtime configuration decides. security_dir is
  // absolute (written relative to the file).
  std::optional<bool> security;
  std::string security_dir;
  std::vector<LaunchParticipant> participants;
};

// The wait before respawning a participant (docs/launch.md): respawn_delay_s, but at least
// kFloor_s, doubled for every run in a row that ended within kStable_s, up to kCeiling_s
// (or respawn_delay_s when longer). A participant that dies at once thus costs one start
// per 8 s, not one per pass of the launcher's loop; one that ran kStable_s starts over.
class RespawnBackoff {
 public:
  static constexpr double kFloor_s = 0.5;
  static constexpr double kCeiling_s = 8.0;
  static constexpr double kStable_s = 10.0;
  // The wait after a run that lasted `ran_s`, for a participant's `respawn_delay_s`.
  double next_delay_s(double respawn_delay_s, double ran_s);

 private:
  int short_runs_ = 0;  // runs in a row that ended within kStable_s
};

// Reads and checks a launch file. exec is looked up relative to the launch file
// (when it contains '/'), else in search_dir, else on PATH.
LaunchDescription read_launch_file(const std::string& path, const std::string& search_dir);

const char* to_string(Respawn respawn);

}  // namespace autotrans::cli
