#pragma once
// The yaw the NMPC is asked to fly: continuous and rate-limited. A trajectory carries one
// constant yaw (trajectory format 1), so a replan or a new goal may ask for any other
// heading from one control cycle to the next; the AutoTrans flights saw the yaw reference
// jump by over 100 degrees in one cycle (issue 19). The limiter moves its reference toward
// the target the shorter way round at no more than `max_rate`, from wherever it is.
//
// Angles in rad, world frame ENU, yaw about +z (the flatness map's Z-X-Y heading);
// results wrapped to (-pi, pi]. Times in ns of the clock in use (wall or simulated).
#include <cstdint>

namespace autotrans::control_reference {

// The signed shortest rotation from `from` to `to`, in (-pi, pi].
double yaw_difference(double from, double to);

class YawLimiter {
 public:
  explicit YawLimiter(double max_rate);  // rad/s, > 0 and finite (std::invalid_argument otherwise)

  double max_rate() const { return max_rate_; }
  bool started() const { return started_; }

  // Starts at `yaw` (the measured heading) at t_ns.
  void reset(double yaw, int64_t t_ns);
  // Moves toward `target` for the time since the last call (none before reset: it
  // resets at `target`) and returns the reference at t_ns. A clock that went back does
  // not move it.
  double update(double target, int64_t t_ns);
  // The reference `ahead_s` after the last update if the target stays: for the nodes of
  // the horizon (node k at k step).
  double predict(double target, double ahead_s) const;
  double reference() const { return yaw_; }

 private:
  double max_rate_;
  bool started_ = false;
  double yaw_ = 0;
  int64_t t_ns_ = 0;
};

}  // namespace autotrans::control_reference
