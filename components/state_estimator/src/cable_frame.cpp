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

}  // namespace autotrans::state_estimator
