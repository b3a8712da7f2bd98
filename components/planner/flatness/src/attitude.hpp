#pragma once
// Attitude and body rates from the thrust vector, its derivative and the yaw
// (construction documented at FlatnessMap::forward). Internal to autotrans_flatness.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace autotrans::planner::detail {

// thrust: F = f R e_z (N, world); thrust_rate: dF/dt (N/s); yaw (rad), yaw_rate (rad/s).
// Writes the body (FLU) -> world attitude and the body-frame angular velocity (rad/s).
void attitude_from_thrust(const Eigen::Vector3d& thrust, const Eigen::Vector3d& thrust_rate,
                          double yaw, double yaw_rate, Eigen::Quaterniond& attitude,
                          Eigen::Vector3d& body_rates);

}  // namespace autotrans::planner::detail
