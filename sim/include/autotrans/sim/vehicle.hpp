// Physical parameters of the quadrotor-cable-payload system, SI units, and the
// schema of config/vehicle.yaml they are read from.
#pragma once

#include <Eigen/Core>

#include "autotrans/runtime/params.hpp"

namespace autotrans::sim {

// Rotors in the contract's order (docs/contract.md): 0 front-right, 1 rear-left,
// 2 front-left, 3 rear-right; 0 and 1 spin counter-clockwise seen from above.
struct RotorParams {
  double thrust_coefficient = 0;  // k_f, N / (rad/s)^2: f_i = k_f n_i^2
  double drag_coefficient = 0;    // k_m, N m / (rad/s)^2: yaw drag torque k_m n_i^2
  double arm_length = 0;          // a, m, from the centre of mass to each rotor axis
  double arm_angle = 0;           // beta, rad, between the body x axis and the front arms
  double time_constant = 0;       // tau_m, s: n_dot = (n_cmd - n) / tau_m
  double min_speed = 0;           // rad/s, lowest commanded speed while armed
  double max_speed = 0;           // rad/s
  double rotor_inertia = 0;       // J_p, kg m^2, spinning part of motor + propeller
};

struct VehicleParams {
  double quad_mass = 0;                                // m_Q, kg
  double payload_mass = 0;                             // m_L, kg
  double cable_length = 0;                             // l, m
  double gravity = 9.81;                               // m/s^2
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   // J, kg m^2, body frame
  Eigen::Vector3d cable_mount = Eigen::Vector3d::Zero();  // mount point, body frame, m from the CoM
  double quad_radius = 0;                              // r_Q, m, collision sphere
  double payload_radius = 0;                           // r_L, m
  double thrust_min = 0, thrust_max = 0;               // N, collective limits for planning
  double tilt_max = 0;                                 // rad
  RotorParams rotor;
};

constexpr double kRpmToRadPerSecond = 2.0 * 3.14159265358979323846 / 60.0;

// Keys of config/vehicle.yaml (units in the names where they are not SI).
runtime::ParamSchema vehicle_schema();
// Converts and checks physical sense (positive masses, length, inertia, ordered
// rotor limits, hover reachable); throws ConfigError naming the key.
VehicleParams vehicle_from(const runtime::Params& params);

}  // namespace autotrans::sim
