#include "autotrans/control_config/vehicle_models.hpp"

namespace autotrans::control_config {

indi::PropellerParams propeller_of(const vehicle::Vehicle& v) {
  indi::PropellerParams p;
  p.thrust_coefficient = v.rotor.thrust_coefficient;
  p.drag_coefficient = v.rotor.drag_coefficient;
  p.arm_length = v.rotor.arm_length;
  p.arm_angle = v.rotor.arm_angle;
  p.rotor_inertia = v.rotor.rotor_inertia;
  p.time_constant = v.rotor.time_constant;
  p.min_speed = v.rotor.min_speed;
  p.max_speed = v.rotor.max_speed;
  return p;
}

nmpc::ModelParams model_of(const vehicle::Vehicle& v) {
  nmpc::ModelParams m;
  m.quad_mass = v.quad_mass;
  m.payload_mass = v.payload_mass;
  m.cable_length = v.cable_length;
  m.gravity = v.gravity;
  return m;
}

indi::RateLoopParams rate_loop_of(const vehicle::Vehicle& v) {
  indi::RateLoopParams p;
  p.inertia = v.inertia;
  p.propeller = propeller_of(v);
  return p;
}

estimator::ExternalForceEstimatorParams estimator_of(const vehicle::Vehicle& v) {
  estimator::ExternalForceEstimatorParams p;
  p.window.quad_mass = v.quad_mass;
  p.window.payload_mass = v.payload_mass;
  p.window.gravity = v.gravity;
  p.propeller = propeller_of(v);
  return p;
}

}  // namespace autotrans::control_config
