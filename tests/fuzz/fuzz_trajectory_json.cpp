// Trajectory files (autotrans-trajectory/1, ../shared/specs/trajectory-v1.md; the
// JSON reader of components/planner/trajectory): what `autotrans check --trajectory`,
// `autotrans bench control` and the plot read. An input is a file's text, through
// parse_trajectory (read_trajectory_file reads the file and calls it). Any input must
// parse or be refused with a TrajectoryError; a parsed one must format and parse back to
// the same text, and convert to a Trajectory sample (trajectory_message::to_message)
// that converts back.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"

using namespace autotrans;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  planner::TrajectoryFile file;
  try {
    file = planner::parse_trajectory(text, "fuzz.json");
  } catch (const planner::TrajectoryError&) {
    return 0;
  }
  const std::string formatted = planner::format_trajectory(file);
  const planner::TrajectoryFile again = planner::parse_trajectory(formatted, "formatted.json");
  if (planner::format_trajectory(again) != formatted) {
    std::fprintf(stderr, "format_trajectory then parse_trajectory is not a round trip\n");
    std::abort();
  }
  const msg::Trajectory sample = trajectory_message::to_message(file, 0);
  if (!file.trajectory.empty()) {
    const planner::PayloadTrajectory back = trajectory_message::from_message(sample);
    if (back.pieces().size() != file.trajectory.pieces().size()) std::abort();
  }
  return 0;
}
