#include "autotrans/indi/indi_controller.hpp"

namespace autotrans::indi {

void IndiParams::validate() const {
  loop.validate();
  filter.validate();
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
      rotor_filter_(params.filter) {}

void IndiController::reset(const Eigen::Vector3d& gyro, const Eigen::Vector4d& rotor_speeds) {
  gyro_filter_.reset(gyro);
  rotor_filter_.reset(rotor_speeds);
}

RotorCommand IndiController::update(const RateCommand& command, const Eigen::Vector3d& gyro,
                                    const Eigen::Vector4d& rotor_speeds) {
  if (!gyro_filter_.initialized()) reset(gyro, rotor_speeds);
  gyro_filter_.update(gyro);
  rotor_filter_.update(rotor_speeds);
  const PropellerModel& model = allocator_.model();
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
  out.allocation = allocator_.allocate(out.demanded_wrench, speeds);
  return out;
}

}  // namespace autotrans::indi
