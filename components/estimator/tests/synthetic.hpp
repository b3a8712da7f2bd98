// Test helpers: the nominal vehicle as estimator parameters, and measurements that
// satisfy the dynamics of force_window.hpp exactly for given external forces.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include <string>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/estimator/external_force_estimator.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::estimator::test_support {

inline vehicle::Vehicle nominal_vehicle() {
  return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
}

inline ExternalForceEstimatorParams estimator_params(const vehicle::Vehicle& v) { return control_config::estimator_of(v); }

struct Truth {
  Eigen::Vector3d quad_force, payload_force;  // f_Q, f_L (f_L orthogonal to rho)
};

// Given the motion (a_Q, rho, tension T), the measurements of a vehicle with these
// external forces: a_L from the payload equation, t from the quadrotor equation,
// attitude tilting e_z onto t, four equal rotor speeds giving |t|.
inline ForceSample exact_sample(const ExternalForceEstimatorParams& p, const Truth& truth,
                                const Eigen::Vector3d& quad_acceleration, const Eigen::Vector3d& cable_direction,
                                double tension) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), rho = cable_direction.normalized();
  const double g = p.window.gravity;
  ForceSample s;
  s.quad_acceleration = quad_acceleration;
  s.cable_direction = rho;
  // m_L a_L = -m_L g e_z - T rho + f_L
  s.payload_acceleration = (truth.payload_force - tension * rho) / p.window.payload_mass - g * up;
  // m_Q a_Q = t - m_Q g e_z + T rho + f_Q
  const Eigen::Vector3d thrust = p.window.quad_mass * (quad_acceleration + g * up) - tension * rho - truth.quad_force;
  s.attitude = Eigen::Quaterniond::FromTwoVectors(up, thrust.normalized());
  s.rotor_speeds.setConstant(std::sqrt(thrust.norm() / (4 * p.propeller.thrust_coefficient)));
  return s;
}

// The same without the propeller round trip, as the window takes it.
inline WindowSample window_sample(const ForceSample& s, double thrust_coefficient) {
  WindowSample w;
  w.quad_acceleration = s.quad_acceleration;
  w.payload_acceleration = s.payload_acceleration;
  w.cable_direction = s.cable_direction;
  w.thrust = thrust_coefficient * s.rotor_speeds.squaredNorm() * (s.attitude * Eigen::Vector3d::UnitZ());
  return w;
}

}  // namespace autotrans::estimator::test_support
