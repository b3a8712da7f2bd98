#include "autotrans/indi/input_selection.hpp"

namespace autotrans::indi {

namespace {

bool fresh(const std::optional<double>& age, double limit) { return age && *age <= limit; }

}  // namespace

InputSelection select_inputs(bool indi_mode, const InputAges& ages, const InputLimits& limits) {
  InputSelection out;
  if (!fresh(ages.gyro, limits.gyro)) out.loop = RateLoopKind::kNone;
  else if (indi_mode && fresh(ages.rotor_speeds, limits.rotor_speeds)) out.loop = RateLoopKind::kIndi;
  else out.loop = RateLoopKind::kPid;
  out.source = fresh(ages.command, limits.command) ? CommandSource::kNmpc
               : fresh(ages.state, limits.state)   ? CommandSource::kHold
                                                   : CommandSource::kDescend;
  return out;
}

std::string describe(const InputSelection& selection, bool indi_mode) {
  if (selection.loop == RateLoopKind::kNone) return "imu stale: not commanding (the flight controller's failsafe flies)";
  std::string out;
  if (indi_mode && selection.loop == RateLoopKind::kPid) out = "rotor_speeds stale: flying the rate PID";
  if (selection.source != CommandSource::kNmpc) {
    if (!out.empty()) out += "; ";
    out += selection.source == CommandSource::kHold ? "rate_thrust_command stale: levelling, holding the height"
                                                    : "rate_thrust_command and state stale: levelling, braking, descending";
  }
  return out;
}

}  // namespace autotrans::indi
