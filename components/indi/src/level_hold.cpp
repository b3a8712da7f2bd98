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
  require(std::isfinite(brake_gain) && brake_gain >= 0, "brake_gain", "must be finite and >= 0");
  require(std::isfinite(max_brake_acceleration) && max_brake_acceleration >= 0, "max_brake_acceleration",
          "must be finite and >= 0");
  require(std::isfinite(brake_duration) && brake_duration >= 0, "brake_duration", "must be finite and >= 0");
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

RateCommand LevelHold::command(double vertical_acceleration, const Eigen::Vector2d& horizontal_acceleration) const {
  const Eigen::Matrix3d r = attitude_.toRotationMatrix();
  const Eigen::Vector3d body_z = r.col(2);
  // The thrust's direction: e_z while levelling; tilted towards a_h while braking. A
  // vertical demand below -g (a hard descent) leaves nothing to tilt: then e_z.
  const Eigen::Vector3d demand(horizontal_acceleration.x(), horizontal_acceleration.y(),
                               params_.gravity + vertical_acceleration);
  const Eigen::Vector3d direction =
      horizontal_acceleration.isZero(0) || demand.z() <= 0 ? Eigen::Vector3d::UnitZ() : demand.normalized();
  RateCommand out;
  out.body_rates = (params_.level_gain * (r.transpose() * body_z.cross(direction)))
                       .cwiseMax(-params_.max_rate)
                       .cwiseMin(params_.max_rate);
  const double cos_tilt = std::max(body_z.z(), params_.min_cos_tilt);
  out.collective_thrust = std::clamp(params_.mass * (params_.gravity + vertical_acceleration) / cos_tilt,
                                     params_.thrust_min, params_.thrust_max);
  return out;
}

RateCommand LevelHold::hold(const Eigen::Quaterniond& attitude, double height, const Eigen::Vector3d& velocity,
                            double dt) {
  attitude_ = attitude.normalized();
  velocity_ = velocity;
  brake_ = true;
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
  return command(params_.position_gain * error + params_.integral_gain * integral_ - params_.velocity_gain * velocity.z(),
                 Eigen::Vector2d::Zero());
}

RateCommand LevelHold::descend(const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force, double dt) {
  has_hold_height_ = false;  // a state that comes back is held where it finds the vehicle
  integral_ = 0;
  // Body rates integrate on the right: q(t + dt) = q(t) exp(omega dt / 2).
  const double angle = gyro.norm() * dt;
  if (angle > 0) attitude_ = attitude_ * Eigen::Quaterniond(Eigen::AngleAxisd(angle, gyro / gyro.norm()));
  attitude_.normalize();
  velocity_ += (attitude_ * specific_force - params_.gravity * Eigen::Vector3d::UnitZ()) * dt;
  return descent_command(dt);
}

RateCommand LevelHold::descend(const Eigen::Quaterniond& attitude, double vertical_velocity, double dt) {
  has_hold_height_ = false;
  integral_ = 0;
  attitude_ = attitude.normalized();
  velocity_ = Eigen::Vector3d(0, 0, vertical_velocity);
  brake_ = false;
  return descent_command(dt);
}

RateCommand LevelHold::descent_command(double dt) {
  descent_time_ += dt;
  const double reference = descent_time_ <= params_.descent_delay ? 0.0 : -params_.descent_speed;
  Eigen::Vector2d brake = Eigen::Vector2d::Zero();
  if (brake_ && descent_time_ <= params_.brake_duration) {
    brake = -params_.brake_gain * velocity_.head<2>();
    const double norm = brake.norm();
    if (norm > params_.max_brake_acceleration) brake *= params_.max_brake_acceleration / norm;
  }
  return command(params_.velocity_gain * (reference - velocity_.z()), brake);
}

}  // namespace autotrans::indi
