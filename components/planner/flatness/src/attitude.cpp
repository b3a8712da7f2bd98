#include "attitude.hpp"

#include <cmath>

namespace autotrans::planner::detail {

namespace {
constexpr double kMinThrust = 1e-9;         // N: below this the body z axis is taken as e_z
constexpr double kMinHeadingCross = 1e-6;   // |z_B x x_C| below this: use the y_C construction
}  // namespace

void attitude_from_thrust(const Eigen::Vector3d& thrust, const Eigen::Vector3d& thrust_rate,
                          double yaw, double yaw_rate, Eigen::Quaterniond& attitude,
                          Eigen::Vector3d& body_rates) {
  // Body z axis and its derivative: z = F/|F|, z_dot = (I - z z^T) F_dot / |F|.
  const double thrust_norm = thrust.norm();
  Eigen::Vector3d z_body = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d z_body_rate = Eigen::Vector3d::Zero();
  if (thrust_norm >= kMinThrust) {
    z_body = thrust / thrust_norm;
    z_body_rate = (thrust_rate - z_body * z_body.dot(thrust_rate)) / thrust_norm;
  }

  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Eigen::Vector3d x_heading(c, s, 0.0);   // x_C
  const Eigen::Vector3d y_heading(-s, c, 0.0);  // y_C = e_z x x_C

  Eigen::Vector3d x_body;
  Eigen::Vector3d y_body;
  const Eigen::Vector3d cross = z_body.cross(x_heading);
  const bool primary = cross.norm() >= kMinHeadingCross;
  if (primary) {
    y_body = cross.normalized();
    x_body = y_body.cross(z_body);
  } else {
    x_body = y_heading.cross(z_body).normalized();
    y_body = z_body.cross(x_body);
  }

  Eigen::Matrix3d rotation;
  rotation.col(0) = x_body;
  rotation.col(1) = y_body;
  rotation.col(2) = z_body;
  attitude = Eigen::Quaterniond(rotation).normalized();

  // World-frame z_dot = omega_world x z_B = omega_y x_B - omega_x y_B.
  const double roll_rate = -z_body_rate.dot(y_body);
  const double pitch_rate = z_body_rate.dot(x_body);
  // Yaw rate from differentiating the heading condition, with y_B_dot = -w_z x_B + w_x z_B
  // and x_B_dot = w_z y_B - w_y z_B:
  //   primary  (x_C . y_B = 0): w_z = (psi_dot y_C.y_B + w_x x_C.z_B) / (x_C.x_B)
  //   fallback (y_C . x_B = 0): w_z = (psi_dot x_C.x_B + w_y y_C.z_B) / (y_C.y_B)
  const double body_yaw_rate =
      primary ? (yaw_rate * y_heading.dot(y_body) + roll_rate * x_heading.dot(z_body)) /
                    x_heading.dot(x_body)
              : (yaw_rate * x_heading.dot(x_body) + pitch_rate * y_heading.dot(z_body)) /
                    y_heading.dot(y_body);
  body_rates = Eigen::Vector3d(roll_rate, pitch_rate, body_yaw_rate);
}

}  // namespace autotrans::planner::detail
