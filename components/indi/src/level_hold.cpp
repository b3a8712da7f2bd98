#include "autotrans/indi/level_hold.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::indi {

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("level hold: ") + field + " " + what);
}

}  // namespace

void LevelHoldParams::validate() const {
  require(std::isfinite(mass) && mass > 0, "mass", "must be finite and > 0");
  require(std::isfinite(gravity) && gravity > 0, "gravity", "must be finite and > 0");
  require(std::isfinite(level_gain) && level_gain > 0, "level_gain", "must be finite and > 0");
  require(std::isfinite(max_rate) && max_rate > 0, "max_rate", "must be finite and > 0");
  require(std::isfinite(position_gain) && position_gain >= 0, "position_gain", "must be finite and >= 0");
  require(std::isfinite(velocity_gain) && velocity_gain > 0, "velocity_gain", "must be finite and > 0");
  require(std::isfinite(integral_gain) && integral_gain >= 0, "integral_gain", "must be finite and >= 0");
  require(std::isfinite(integral_limit) && integral_limit >= 0, "integral_limit", "must be finite and >= 0");
  require(std::isfinite(descent_speed) && descent_speed > 0, "descent_speed", "must be finite and > 0");
  require(std::isfinite(descent_delay) && descent_delay >= 0, "descent_delay", "must be finite and >= 0");
  require(std::isfinite(min_cos_tilt) && min_cos_tilt > 0 && min_cos_tilt <= 1, "min_cos_tilt", "must be in (0, 1]");
  require(std::isfinite(thrust_min) && thrust_min >= 0, "thrust_min", "must be finite and >= 0");
  require(std::isfinite(thrust_max) && thrust_max > thrust_min, "thrust_max", "must be finite and > thrust_min");
}

LevelHold::LevelHold(const LevelHoldParams& params) : params_(params) { params_.validate(); }

void LevelHold::reset() {
  has_hold_height_ = false;
  integral_ = 0;
  descent_time_ = 0;
}

RateCommand LevelHold::command(double vertical_acceleration) const {
  const Eigen::Matrix3d r = attitude_.toRotationMatrix();
  const Eigen::Vector3d body_z = r.col(2);
  RateCommand out;
  out.body_rates = (params_.level_gain * (r.transpose() * body_z.cross(Eigen::Vector3d::UnitZ())))
                       .cwiseMax(-params_.max_rate)
                       .cwiseMin(params_.max_rate);
  const double cos_tilt = std::max(body_z.z(), params_.min_cos_tilt);
  out.collective_thrust = std::clamp(params_.mass * (params_.gravity + vertical_acceleration) / cos_tilt,
                                     params_.thrust_min, params_.thrust_max);
  return out;
}

RateCommand LevelHold::hold(const Eigen::Quaterniond& attitude, double height, double vertical_velocity, double dt) {
  attitude_ = attitude.normalized();
  vertical_velocity_ = vertical_velocity;
  descent_time_ = 0;
  if (!has_hold_height_) {
    hold_height_ = height;
    integral_ = 0;
    has_hold_height_ = true;
  }
  const double error = hold_height_ - height;
  // The integral is bounded where its acceleration reaches the limit (no wind-up).
  if (params_.integral_gain > 0) {
    const double bound = params_.integral_limit / params_.integral_gain;
    integral_ = std::clamp(integral_ + error * dt, -bound, bound);
  }
  return command(params_.position_gain * error + params_.integral_gain * integral_ -
                 params_.velocity_gain * vertical_velocity);
}

RateCommand LevelHold::descend(const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force, double dt) {
  has_hold_height_ = false;  // a state that comes back is held where it finds the vehicle
  integral_ = 0;
  // Body rates integrate on the right: q(t + dt) = q(t) exp(omega dt / 2).
  const double angle = gyro.norm() * dt;
  if (angle > 0) attitude_ = attitude_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, gyro / gyro.norm()));
  attitude_.normalize();
  vertical_velocity_ += ((attitude_ * specific_force).z() - params_.gravity) * dt;
  return descent_command(dt);
}

RateCommand LevelHold::descend(const Eigen::Quaterniond& attitude, double vertical_velocity, double dt) {
  has_hold_height_ = false;
  integral_ = 0;
  attitude_ = attitude.normalized();
  vertical_velocity_ = vertical_velocity;
  return descent_command(dt);
}

RateCommand LevelHold::descent_command(double dt) {
  descent_time_ += dt;
  const double reference = descent_time_ <= params_.descent_delay ? 0.0 : -params_.descent_speed;
  return command(params_.velocity_gain * (reference - vertical_velocity_));
}

}  // namespace autotrans::indi
