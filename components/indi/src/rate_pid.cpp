#include "autotrans/indi/rate_pid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace autotrans::indi {

namespace {

void require_non_negative(const Eigen::Vector3d& value, const char* field) {
  if (!value.allFinite() || value.minCoeff() < 0)
    throw std::invalid_argument(std::string(field) + " must be finite and not negative on every axis");
}

}  // namespace

void RatePidParams::validate() const {
  loop.validate();
  if (!gains.p.allFinite() || !(gains.p.minCoeff() > 0))
    throw std::invalid_argument("pid p must be positive and finite on every axis");
  require_non_negative(gains.i, "pid i");
  require_non_negative(gains.integral_limit, "pid integral_limit");
  require_non_negative(gains.d, "pid d");
  require_non_negative(gains.feedforward, "pid feedforward");
  ButterworthParams{gyro_cutoff_hz, sample_rate_hz}.validate();
  if (!(derivative_cutoff_hz > 0) || !(derivative_cutoff_hz < 0.5 * sample_rate_hz))
    throw std::invalid_argument("pid derivative_cutoff_hz must be positive and below half the sample rate");
}

namespace {

const RatePidParams& validated(const RatePidParams& params) {
  params.validate();
  return params;
}

}  // namespace

RatePid::RatePid(const RatePidParams& params)
    : params_(validated(params)),
      allocator_(PropellerModel(params.loop.propeller)),
      gyro_filter_(ButterworthParams{params.gyro_cutoff_hz, params.sample_rate_hz}) {
  // ArduPilot's LowPassFilter: y += a (x - y), a = T / (T + 1 / (2 pi f_c)).
  const double period = 1.0 / params_.sample_rate_hz;
  derivative_smoothing_ = period / (period + 1.0 / (2.0 * std::numbers::pi * params_.derivative_cutoff_hz));
}

void RatePid::reset(const Eigen::Vector3d& gyro) {
  gyro_filter_.reset(gyro);
  filtered_acceleration_.setZero();
  integrator_.setZero();
  limited_.setConstant(false);
}

RotorCommand RatePid::update(const RateCommand& command, const Eigen::Vector3d& gyro) {
  if (!gyro_filter_.initialized()) reset(gyro);
  gyro_filter_.update(gyro);
  const Eigen::Vector3d& rates = gyro_filter_.value();
  filtered_acceleration_ += derivative_smoothing_ * (gyro_filter_.derivative() - filtered_acceleration_);
  const RatePidGains& k = params_.gains;
  const double period = 1.0 / params_.sample_rate_hz;
  const Eigen::Vector3d error = command.body_rates - rates;
  for (int axis = 0; axis < 3; ++axis) {
    // While the axis is limited, the integrator may only unwind.
    const bool unwinding = integrator_(axis) * error(axis) < 0;
    if (!limited_(axis) || unwinding) integrator_(axis) += k.i(axis) * error(axis) * period;
    integrator_(axis) = std::clamp(integrator_(axis), -k.integral_limit(axis), k.integral_limit(axis));
  }
  const Eigen::Vector3d commanded_acceleration = k.p.cwiseProduct(error) + integrator_ -
                                                 k.d.cwiseProduct(filtered_acceleration_) +
                                                 k.feedforward.cwiseProduct(command.body_rates) +
                                                 command.angular_acceleration;
  const Eigen::Matrix3d& inertia = params_.loop.inertia;
  RotorCommand out;
  out.demanded_wrench << command.collective_thrust,
      inertia * commanded_acceleration + rates.cross(inertia * rates);
  out.allocation = allocator_.allocate_steady(out.demanded_wrench);
  const Allocation& a = out.allocation;
  const bool roll_pitch_limited = a.thrust_limited || a.roll_pitch_scale < 1.0;
  limited_ << roll_pitch_limited, roll_pitch_limited, a.thrust_limited || a.yaw_limited;
  return out;
}

}  // namespace autotrans::indi
