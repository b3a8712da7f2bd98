#include "autotrans/planner/goal_memory.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace autotrans::planner {

namespace {
constexpr const char* kTag = "autotrans-goal/1";
}  // namespace

void remember_goal(const std::string& path, const RememberedGoal& goal) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::trunc);
    char line[256];
    std::snprintf(line, sizeof line, "%s %lld %llu %.17g %.17g %.17g %.17g %lld\n", kTag,
                  static_cast<long long>(goal.stamp_ns), static_cast<unsigned long long>(goal.seq), goal.payload.x(),
                  goal.payload.y(), goal.payload.z(), goal.yaw, static_cast<long long>(goal.accepted_unix_ns));
    out << line;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw std::runtime_error("cannot write the goal memory " + temporary);
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot move the goal memory into place at " + path);
  }
}

std::optional<RememberedGoal> recall_goal(const std::string& path, double max_age_s, int64_t now_unix_ns,
                                          std::string* why) {
  const auto refuse = [&](const std::string& reason) -> std::optional<RememberedGoal> {
    if (why) *why = reason;
    return std::nullopt;
  };
  std::ifstream in(path);
  if (!in) return refuse("none");
  std::string tag;
  long long stamp = 0, accepted = 0;
  unsigned long long seq = 0;
  RememberedGoal goal;
  if (!(in >> tag >> stamp >> seq >> goal.payload.x() >> goal.payload.y() >> goal.payload.z() >> goal.yaw >> accepted) ||
      tag != kTag || !goal.payload.allFinite() || !std::isfinite(goal.yaw))
    return refuse("not a goal file: " + path);
  goal.stamp_ns = stamp;
  goal.seq = seq;
  goal.accepted_unix_ns = accepted;
  const double age_s = 1e-9 * static_cast<double>(now_unix_ns - accepted);
  if (age_s < 0 || age_s > max_age_s) {
    char line[160];
    std::snprintf(line, sizeof line, "the goal in %s is %.1f s old (at most %.1f s is taken up)", path.c_str(), age_s,
                  max_age_s);
    return refuse(line);
  }
  return goal;
}

void forget_goal(const std::string& path) { std::remove(path.c_str()); }

}  // namespace autotrans::planner
