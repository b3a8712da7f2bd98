#pragma once
// The planner participant's memory of the goal it accepted, so that a planner restarted
// after a crash (or respawned by `autotrans launch`) takes it up again: the operator's
// `topic pub goal` has long exited, and a latched sample lives only as long as its writer.
// One line of text in a file, written to a temporary file and renamed into place (never
// half written), removed when the planner stops cleanly. World frame ENU, m, rad.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>

namespace autotrans::planner {

struct RememberedGoal {
  int64_t stamp_ns = 0;        // the goal sample's header.stamp_ns
  uint64_t seq = 0;            // and header.seq (which sample it was)
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  int64_t accepted_unix_ns = 0;  // wall time (UTC) of acceptance
};

// Throws std::runtime_error naming the path when it cannot be written.
void remember_goal(const std::string& path, const RememberedGoal& goal);

// The remembered goal if the file holds one accepted at most max_age_s before now
// (UTC, ns). Otherwise nullopt and, in *why, the reason ("none", "... s old", "not a
// goal file: ..."), which the caller logs.
std::optional<RememberedGoal> recall_goal(const std::string& path, double max_age_s, int64_t now_unix_ns,
                                          std::string* why);

// Removes the file (no error when it is not there).
void forget_goal(const std::string& path);

}  // namespace autotrans::planner
