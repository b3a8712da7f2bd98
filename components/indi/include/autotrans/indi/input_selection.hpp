// What autotrans-indi flies, from the ages of its inputs by the clock in use
// (docs/contract.md "Maximum ages", docs/reliability.md). Two choices:
//
//   the rate loop:   INDI needs the gyro and the measured rotor speeds; with the rotor
//                    speeds stale it falls back to the rate PID (rate_pid.hpp, which needs
//                    the gyro only), as a flight controller without RPM telemetry flies;
//                    with the gyro stale no loop can run: nothing is commanded, and the
//                    flight controller's own failsafe (the simulator bridge's, INDI gone)
//                    takes over once the last motor command is too old.
//   the command:     the NMPC's rate_thrust_command while it is fresh; otherwise
//                    LevelHold (level_hold.hpp): holding the height on a fresh state, or
//                    descending (and braking) on the IMU alone.
//
// An age is in seconds; an input never received has none (std::nullopt), which counts as
// stale. A limit holds inclusively: age <= limit is fresh.
#pragma once

#include <optional>
#include <string>

namespace autotrans::indi {

enum class RateLoopKind { kIndi, kPid, kNone };
enum class CommandSource { kNmpc, kHold, kDescend };

struct InputAges {
  std::optional<double> command, state, gyro, rotor_speeds;  // s
};

struct InputLimits {
  double command = 0.05;       // failsafe.command_max_age_s, s
  double state = 0.05;         // failsafe.state_max_age_s, s
  double gyro = 0.02;          // imu_max_age_s, s
  double rotor_speeds = 0.02;  // rotor_speeds_max_age_s, s
};

struct InputSelection {
  RateLoopKind loop = RateLoopKind::kNone;
  CommandSource source = CommandSource::kDescend;
  bool operator==(const InputSelection&) const = default;
};

// indi_mode: the configured loop is INDI (mode: indi); otherwise the rate PID, which never
// needs the rotor speeds.
InputSelection select_inputs(bool indi_mode, const InputAges& ages, const InputLimits& limits);

// Why a selection differs from the configured one, for the log and the heartbeat: empty
// when it is the configured loop flying the NMPC's command.
std::string describe(const InputSelection& selection, bool indi_mode);

}  // namespace autotrans::indi
