// Mission files (autotrans-mission/1, components/cli/mission_file.*): what `autotrans
// mission FILE` and `scripts/autotrans demo --mission FILE` read, with the scenario and
// vehicle files they name. An input is a file's bytes at missions/mission.yaml in a
// directory whose scenarios/ is the repository's config/scenarios (so "../scenarios/X"
// names a real scenario); the configuration directory is the repository's config/. Any
// input must be read or refused with a ConfigError.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "autotrans/runtime/params.hpp"
#include "fuzz_input.hpp"
#include "mission_file.hpp"

using namespace autotrans;

namespace {

const std::string kConfigDir = AUTOTRANS_SOURCE_DIR "/config";

std::string prepare() {
  const auto missions = fuzz::work_dir() / "missions";
  std::filesystem::create_directories(missions);
  std::error_code ignored;
  std::filesystem::create_directory_symlink(kConfigDir + "/scenarios", fuzz::work_dir() / "scenarios", ignored);
  std::filesystem::create_symlink(kConfigDir + "/vehicle.yaml", fuzz::work_dir() / "vehicle.yaml", ignored);
  return missions.string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string missions = prepare();
  const std::string path = fuzz::as_file(data, size, "missions/mission.yaml");
  try {
    const cli::Mission mission = cli::read_mission_file(path, kConfigDir);
    if (mission.goals.empty() || !(mission.time_limit_s > 0)) {
      std::fprintf(stderr, "a mission without goals or time limit was accepted\n");
      std::abort();
    }
    for (const auto& goal : mission.goals) {
      if (!goal.payload.allFinite() || !std::isfinite(goal.yaw) || !std::isfinite(goal.hold_s)) {
        std::fprintf(stderr, "a non-finite goal was accepted\n");
        std::abort();
      }
    }
    (void)cli::mission_yaml(mission);
  } catch (const runtime::ConfigError&) {
  }
  return 0;
}
