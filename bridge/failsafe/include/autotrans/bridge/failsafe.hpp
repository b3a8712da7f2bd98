// The simulator bridge's own failsafe, as a flight controller's would be
// (docs/reliability.md, "INDI gone"): when motor_command is older than its age limit the
// bridge stops applying the last one and flies the vehicle itself, on its own estimate of
// attitude, body rates and vertical velocity (the simulator's; a hardware bridge's flight
// controller has its EKF): LevelHold's descent (level_hold.hpp: level without turning,
// descend at descent_speed) through the baseline rate PID (rate_pid.hpp), the loop a
// flight controller has on board. World frame ENU, body FLU, SI units.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autotrans/indi/level_hold.hpp"
#include "autotrans/indi/rate_pid.hpp"

namespace autotrans::bridge {

struct FailsafeParams {
  double motor_command_max_age_s = 0.02;  // s, > 0: 10 periods of the 500 Hz motor commands
  indi::LevelHoldParams level;            // its descent (descent_delay: the time before it sinks)
  indi::RatePidParams rate_pid;           // sample_rate_hz = the rate update() is called at
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class Failsafe {
 public:
  explicit Failsafe(const FailsafeParams& params);  // validates

  // The next update() starts afresh: filters, integrator, the descent's clock.
  void reset();
  // Rotor speed commands (rad/s) for one period of 1 / rate_pid.sample_rate_hz.
  Eigen::Vector4d update(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rates,
                         double vertical_velocity);

  const FailsafeParams& params() const { return params_; }

 private:
  FailsafeParams params_;
  indi::LevelHold level_;
  indi::RatePid rate_pid_;
  bool fresh_ = true;
};

}  // namespace autotrans::bridge
