#include "autotrans/indi/propeller_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::indi {

namespace {

void require(bool condition, const char* field, const std::string& rule, double value) {
  if (!condition) throw std::invalid_argument(std::string(field) + " " + rule + " (got " + std::to_string(value) + ")");
}

}  // namespace

void PropellerParams::validate() const {
  require(thrust_coefficient > 0 && std::isfinite(thrust_coefficient), "thrust_coefficient", "must be positive", thrust_coefficient);
  require(drag_coefficient > 0 && std::isfinite(drag_coefficient), "drag_coefficient", "must be positive", drag_coefficient);
  require(arm_length > 0 && std::isfinite(arm_length), "arm_length", "must be positive", arm_length);
  require(arm_angle > 0 && arm_angle < 0.5 * M_PI, "arm_angle", "must be in (0, pi/2) rad", arm_angle);
  require(rotor_inertia >= 0 && std::isfinite(rotor_inertia), "rotor_inertia", "must not be negative", rotor_inertia);
  require(time_constant > 0 && std::isfinite(time_constant), "time_constant", "must be positive", time_constant);
  require(min_speed >= 0 && std::isfinite(min_speed), "min_speed", "must not be negative", min_speed);
  require(max_speed > min_speed && std::isfinite(max_speed), "max_speed", "must exceed min_speed", max_speed);
}

PropellerModel::PropellerModel(const PropellerParams& params) : params_(params) {
  params.validate();
  const double ax = params.arm_length * std::cos(params.arm_angle);
  const double ay = params.arm_length * std::sin(params.arm_angle);
  // front-right, rear-left, front-left, rear-right
  const Eigen::Vector4d x(ax, -ax, ax, -ax), y(-ay, ay, ay, -ay);
  spin_ << 1, 1, -1, -1;
  const double k_f = params.thrust_coefficient, k_m = params.drag_coefficient;
  g1_.row(0).setConstant(k_f);        // f     = k_f sum n_i^2
  g1_.row(1) = k_f * y.transpose();   // tau_x = k_f sum y_i n_i^2
  g1_.row(2) = -k_f * x.transpose();  // tau_y = -k_f sum x_i n_i^2
  g1_.row(3) = -k_m * spin_.transpose();
  g2_.setZero();
  g2_.row(3) = -params.rotor_inertia * spin_.transpose();
  g1_inverse_ = g1_.inverse();
}

}  // namespace autotrans::indi
