// What the angular-rate loops (IndiController, RatePid) take and return.
// Body frame FLU, SI units.
#pragma once

#include <Eigen/Core>

#include "autotrans/indi/propeller_model.hpp"
#include "autotrans/indi/rotor_allocation.hpp"

namespace autotrans::indi {

// From the NMPC (topic rate_thrust_command).
struct RateCommand {
  double collective_thrust = 0;                                  // f_tc, N along body z
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();          // omega_r, rad/s
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // omega_dot_r, rad/s^2 (feed-forward)
};

struct RotorCommand {
  Eigen::Vector4d demanded_wrench = Eigen::Vector4d::Zero();  // [f; tau] before saturation, N and N m
  Allocation allocation;                                       // rotor speed commands and what they produce
};

// Shared by both loops.
struct RateLoopParams {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();          // J, kg m^2, body frame, symmetric positive definite
  Eigen::Vector3d rate_gain = Eigen::Vector3d(20, 20, 20);    // K_omega of INDI (diagonal), 1/s, positive
  PropellerParams propeller;
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

}  // namespace autotrans::indi
