// Which payload trajectory is in force at each instant, for the NMPC's horizon and for
// anyone measuring tracking against it. A replan starts its trajectory at a switch
// time in the future (the planner's look_ahead: the new trajectory continues the one
// in force at that time exactly), so a trajectory received is not in force at once:
// until its start the one before it still is. Flying the new one from its receipt,
// clamped to its first point, would put the reference look_ahead ahead of the vehicle
// (a jump of look_ahead x speed, 0.6 m at 2 m/s) at every replan.
//
// Rule: every trajectory is in force from its start time on, until a later one's start;
// a trajectory received while none is in force is in force at once (before its start it
// is clamped to its first point: a hover reference there). A trajectory received
// replaces those waiting whose start is not before its own (it continues the one in
// force at its start, so they are superseded); those starting before it stay, and the
// chain old -> waiting -> new is flown in its turn. Times are the node's clock, ns.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "autotrans/control_reference/reference_sampler.hpp"
#include "autotrans/control_reference/yaw_limiter.hpp"
#include "autotrans/planner/trajectory.hpp"

namespace autotrans::control_reference {

struct ScheduledTrajectory {
  planner::PayloadTrajectory trajectory;
  int64_t start_ns = 0;  // clock time of the trajectory's t = 0, and when it takes over
  double yaw = 0;        // rad, constant yaw of the trajectory
};

class TrajectorySchedule {
 public:
  void receive(ScheduledTrajectory next);
  // Drops the trajectories a started later one has replaced.
  void advance(int64_t now_ns);
  bool empty() const { return entries_.empty(); }
  // The trajectory in force at `t_ns`; nullptr when none was received.
  const ScheduledTrajectory* in_force(int64_t t_ns) const;
  size_t waiting(int64_t now_ns) const;  // received, not yet in force at now_ns

  // The reference of one instant from the trajectory in force then. Requires !empty().
  nmpc::ReferencePoint at(const ReferenceSampler& sampler, int64_t t_ns) const;
  // out[k]: the reference at t_ns + k step_s, each node from the trajectory in force at
  // its own time (so a horizon reaching past a switch follows the new trajectory there).
  // Requires !empty(). Allocation-free.
  void sample(const ReferenceSampler& sampler, int64_t t_ns, double step_s, std::vector<nmpc::ReferencePoint>& out) const;
  // The same with the yaw of node k taken from `yaw` (updated to t_ns by the caller):
  // yaw.predict(the yaw of the trajectory in force at node k, k step_s).
  void sample(const ReferenceSampler& sampler, int64_t t_ns, double step_s, const YawLimiter& yaw,
              std::vector<nmpc::ReferencePoint>& out) const;

 private:
  // entries_[0] is in force (or, alone, will be); the rest by increasing start.
  std::deque<ScheduledTrajectory> entries_;
};

}  // namespace autotrans::control_reference
