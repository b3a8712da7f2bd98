#include "autotrans/state_estimator/cable_frame.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace autotrans::state_estimator {

Eigen::Matrix3d cable_frame(const Eigen::Vector3d& cable_direction) {
  const Eigen::Vector3d up_the_cable = -cable_direction / cable_direction.norm();
  // Reference axis: world x unless the cable is nearly along it.
  const int reference_axis = std::abs(up_the_cable.x()) > kCableFrameSwitch ? 1 : 0;
  Eigen::Vector3d x_axis = -up_the_cable(reference_axis) * up_the_cable;
  x_axis(reference_axis) += 1.0;
  x_axis.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = x_axis;
  frame.col(1) = up_the_cable.cross(x_axis);
  frame.col(2) = up_the_cable;
  return frame;
}

Eigen::Matrix3d cable_frame_jacobian(const Eigen::Vector3d& cable_direction, const Eigen::Vector3d& v) {
  const double length = cable_direction.norm();
  const Eigen::Vector3d z = -cable_direction / length;
  const int k = std::abs(z.x()) > kCableFrameSwitch ? 1 : 0;
  Eigen::Vector3d u = -z(k) * z;
  u(k) += 1.0;
  const double s = u.norm();
  const Eigen::Vector3d x = u / s;
  // du/dz = -(z e^T + z_k I)
  Eigen::Matrix3d du_dz = -z(k) * Eigen::Matrix3d::Identity();
  du_dz.col(k) -= z;
  const Eigen::Matrix3d dx_dz = (Eigen::Matrix3d::Identity() - x * x.transpose()) * du_dz / s;
  auto skew = [](const Eigen::Vector3d& a) {
    Eigen::Matrix3d m;
    m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return m;
  };
  const Eigen::Matrix3d dy_dz = -skew(x) + skew(z) * dx_dz;
  const Eigen::Matrix3d dz_dd = -(Eigen::Matrix3d::Identity() - z * z.transpose()) / length;
  return (v.x() * dx_dz + v.y() * dy_dz + v.z() * Eigen::Matrix3d::Identity()) * dz_dd;
}

}  // namespace autotrans::state_estimator
