#include "autotrans/indi/indi_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace autotrans::indi {

namespace {

// The estimator's prior and filter come from the controller's model and filter.
MotorTimeConstantEstimatorParams estimator_params(const IndiParams& params) {
  MotorTimeConstantEstimatorParams p = params.time_constant_estimator;
  p.nominal_time_constant = params.loop.propeller.time_constant;
  p.filter = params.filter;
  return p;
}

}  // namespace

void IndiParams::validate() const {
  loop.validate();
  filter.validate();
  estimator_params(*this).validate();
}

namespace {

const IndiParams& validated(const IndiParams& params) {
  params.validate();
  return params;
}

}  // namespace

IndiController::IndiController(const IndiParams& params)
    : params_(validated(params)),
      allocator_(PropellerModel(params.loop.propeller)),
      gyro_filter_(params.filter),
      rotor_filter_(params.filter),
      time_constant_estimator_(estimator_params(params)),
      time_constant_(params.loop.propeller.time_constant) {}

void IndiController::reset(const Eigen::Vector3d& gyro, const Eigen::Vector4d& rotor_speeds) {
  gyro_filter_.reset(gyro);
  rotor_filter_.reset(rotor_speeds);
  time_constant_estimator_.reset(rotor_speeds);
  modelled_speeds_ = rotor_speeds;
  time_constant_ = params_.loop.propeller.time_constant;
}

RotorCommand IndiController::update(const RateCommand& command, const Eigen::Vector3d& gyro,
                                    const Eigen::Vector4d& rotor_speeds) {
  if (!gyro_filter_.initialized()) reset(gyro, rotor_speeds);
  gyro_filter_.update(gyro);
  rotor_filter_.update(rotor_speeds);
  const PropellerModel& model = allocator_.model();
  const PropellerParams& propeller = model.params();
  const Eigen::Vector4d& speeds = rotor_filter_.value();
  // tau_f = [G1 n_f^2 + G2 n_dot_f]_tau
  rotor_torque_ = model.wrench(speeds, rotor_filter_.derivative()).tail<3>();
  // omega_dot_c = K (omega_r - omega_f) + omega_dot_r
  const Eigen::Vector3d commanded_acceleration =
      params_.loop.rate_gain.cwiseProduct(command.body_rates - gyro_filter_.value()) + command.angular_acceleration;
  RotorCommand out;
  // tau_c = tau_f + J (omega_dot_c - omega_dot_f)
  out.demanded_wrench << command.collective_thrust,
      rotor_torque_ + params_.loop.inertia * (commanded_acceleration - gyro_filter_.derivative());
  const bool compensate = params_.compensate_motor_lag;
  // The speeds the rotors have now: the motor model's with compensation, else n_f.
  const Eigen::Vector4d& now = compensate ? modelled_speeds_ : speeds;
  // With compensation a slower motor behaves as one of time constant tau_m towards n_d
  // (ratio tau_hat / tau_m); a faster one is left as it is (ratio 1, tau_hat).
  const double ratio = compensate ? std::max(1.0, time_constant_ / propeller.time_constant) : 1.0;
  out.allocation = allocator_.allocate(out.demanded_wrench, now, time_constant_ / ratio, 1.0);
  if (compensate) {
    // n_c = n_model + ratio (n_d - n_model), within the limits.
    out.allocation.rotor_speeds = (now + ratio * (out.allocation.rotor_speeds - now))
                                      .cwiseMax(propeller.min_speed)
                                      .cwiseMin(propeller.max_speed);
  }
  const Eigen::Vector4d& sent = out.allocation.rotor_speeds;
  // The motor model over one sample, exact for a held command: n += (1 - e^{-T/tau}) (n_c - n).
  if (time_constant_ != model_time_constant_) {  // the exponential only when tau_hat moved
    model_time_constant_ = time_constant_;
    model_gain_ = 1.0 - std::exp(-1.0 / (params_.filter.sample_rate_hz * time_constant_));
  }
  modelled_speeds_ += model_gain_ * (sent - modelled_speeds_);
  if (params_.estimate_time_constant) time_constant_ = time_constant_estimator_.update(sent, rotor_speeds);
  return out;
}

}  // namespace autotrans::indi
