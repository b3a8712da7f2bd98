#include "autotrans/control_reference/trajectory_schedule.hpp"

#include <cmath>
#include <stdexcept>

namespace autotrans::control_reference {

namespace {
double seconds_since(int64_t start_ns, int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns - start_ns); }
}  // namespace

void TrajectorySchedule::receive(ScheduledTrajectory next) {
  // Superseded: waiting ones (never the first) that would start at or after this one.
  while (entries_.size() > 1 && entries_.back().start_ns >= next.start_ns) entries_.pop_back();
  entries_.push_back(std::move(next));
}

void TrajectorySchedule::advance(int64_t now_ns) {
  while (entries_.size() > 1 && entries_[1].start_ns <= now_ns) entries_.pop_front();
}

const ScheduledTrajectory* TrajectorySchedule::in_force(int64_t t_ns) const {
  if (entries_.empty()) return nullptr;
  size_t k = 0;
  while (k + 1 < entries_.size() && entries_[k + 1].start_ns <= t_ns) ++k;
  return &entries_[k];
}

size_t TrajectorySchedule::waiting(int64_t now_ns) const {
  size_t count = 0;
  for (size_t k = 1; k < entries_.size(); ++k) count += entries_[k].start_ns > now_ns;
  return count;
}

nmpc::ReferencePoint TrajectorySchedule::at(const ReferenceSampler& sampler, int64_t t_ns) const {
  const ScheduledTrajectory* trajectory = in_force(t_ns);
  if (!trajectory) throw std::logic_error("TrajectorySchedule::at: no trajectory received");
  return sampler.at(trajectory->trajectory, trajectory->yaw, seconds_since(trajectory->start_ns, t_ns));
}

void TrajectorySchedule::sample(const ReferenceSampler& sampler, int64_t t_ns, double step_s,
                                std::vector<nmpc::ReferencePoint>& out) const {
  const ScheduledTrajectory* first = in_force(t_ns);
  if (!first) throw std::logic_error("TrajectorySchedule::sample: no trajectory received");
  sampler.sample(first->trajectory, first->yaw, seconds_since(first->start_ns, t_ns), step_s, out);
  for (size_t k = 1; k < out.size(); ++k) {
    const int64_t node_ns = t_ns + std::llround(static_cast<double>(k) * step_s * 1e9);
    const ScheduledTrajectory* node_trajectory = in_force(node_ns);
    if (node_trajectory != first)
      out[k] = sampler.at(node_trajectory->trajectory, node_trajectory->yaw,
                          seconds_since(node_trajectory->start_ns, node_ns));
  }
}

void TrajectorySchedule::sample(const ReferenceSampler& sampler, int64_t t_ns, double step_s, const YawLimiter& yaw,
                                std::vector<nmpc::ReferencePoint>& out) const {
  if (!in_force(t_ns)) throw std::logic_error("TrajectorySchedule::sample: no trajectory received");
  for (size_t k = 0; k < out.size(); ++k) {
    const double ahead_s = static_cast<double>(k) * step_s;
    const int64_t node_ns = t_ns + std::llround(ahead_s * 1e9);
    const ScheduledTrajectory* node_trajectory = in_force(node_ns);
    out[k] = sampler.at(node_trajectory->trajectory, yaw.predict(node_trajectory->yaw, ahead_s),
                        seconds_since(node_trajectory->start_ns, node_ns));
  }
}

}  // namespace autotrans::control_reference
