#include "autotrans/bridge/failsafe.hpp"

#include <cmath>
#include <stdexcept>

namespace autotrans::bridge {

void FailsafeParams::validate() const {
  if (!(std::isfinite(motor_command_max_age_s) && motor_command_max_age_s > 0))
    throw std::invalid_argument("bridge failsafe: motor_command_max_age_s must be finite and > 0");
  level.validate();
  rate_pid.validate();
}

namespace {
const FailsafeParams& validated(const FailsafeParams& params) {
  params.validate();
  return params;
}
}  // namespace

Failsafe::Failsafe(const FailsafeParams& params)
    : params_(validated(params)), level_(params.level), rate_pid_(params.rate_pid) {}

void Failsafe::reset() {
  level_.reset();
  fresh_ = true;
}

Eigen::Vector4d Failsafe::update(const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rates,
                                 double vertical_velocity) {
  if (fresh_) {
    rate_pid_.reset(body_rates);
    fresh_ = false;
  }
  const indi::RateCommand command =
      level_.descend(attitude, vertical_velocity, 1.0 / params_.rate_pid.sample_rate_hz);
  return rate_pid_.update(command, body_rates).allocation.rotor_speeds;
}

}  // namespace autotrans::bridge
