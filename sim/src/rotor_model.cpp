#include "autotrans/sim/rotor_model.hpp"

#include <Eigen/LU>
#include <cmath>

namespace autotrans::sim {

RotorModel::RotorModel(const vehicle::RotorParams& params) : params_(params) {
  const double ax = params.arm_length * std::cos(params.arm_angle);
  const double ay = params.arm_length * std::sin(params.arm_angle);
  // front-right, rear-left, front-left, rear-right
  positions_ << ax, -ax, ax, -ax,  //
      -ay, ay, ay, -ay;
  spin_ << 1, 1, -1, -1;
  for (int i = 0; i < 4; ++i) {
    const double x = positions_(0, i), y = positions_(1, i);
    // thrust along +z at (x, y, 0): torque = r x f = (y f, -x f, 0)
    g1_(0, i) = params.thrust_coefficient;
    g1_(1, i) = y * params.thrust_coefficient;
    g1_(2, i) = -x * params.thrust_coefficient;
    // a counter-clockwise rotor's air drag and its motor's reaction turn the body clockwise
    g1_(3, i) = -spin_(i) * params.drag_coefficient;
    g2_.col(i).setZero();
    g2_(3, i) = -spin_(i) * params.rotor_inertia;
  }
  g1_inverse_ = g1_.inverse();
}

}  // namespace autotrans::sim
