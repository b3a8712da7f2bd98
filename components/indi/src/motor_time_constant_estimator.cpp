#include "autotrans/indi/motor_time_constant_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::indi {

namespace {

void require(bool condition, const char* field, const char* rule) {
  if (!condition) throw std::invalid_argument(std::string("time_constant_estimator.") + field + " " + rule);
}

const MotorTimeConstantEstimatorParams& validated(const MotorTimeConstantEstimatorParams& params) {
  params.validate();
  return params;
}

}  // namespace

void MotorTimeConstantEstimatorParams::validate() const {
  require(nominal_time_constant > 0 && std::isfinite(nominal_time_constant), "nominal_time_constant", "must be positive");
  filter.validate();
  require(command_delay_samples >= 0 && command_delay_samples <= MotorTimeConstantEstimator::kMaxDelay,
          "command_delay_samples", "must be in [0, 8]");
  require(forgetting_time > 0 && std::isfinite(forgetting_time), "forgetting_time", "must be positive");
  require(min_excitation >= 0 && std::isfinite(min_excitation), "min_excitation", "must not be negative");
  require(prior_weight > 0 && std::isfinite(prior_weight), "prior_weight", "must be positive");
  require(min_scale > 0 && min_scale <= 1, "min_scale", "must be in (0, 1]");
  require(max_scale >= 1 && std::isfinite(max_scale), "max_scale", "must be at least 1");
}

MotorTimeConstantEstimator::MotorTimeConstantEstimator(const MotorTimeConstantEstimatorParams& params)
    : params_(validated(params)), command_filter_(params.filter), speed_filter_(params.filter) {
  forgetting_ = std::exp(-1.0 / (params_.forgetting_time * params_.filter.sample_rate_hz));
  delay_line_.setZero();
  reset(Eigen::Vector4d::Zero());
  initialized_ = false;
}

void MotorTimeConstantEstimator::reset(const Eigen::Vector4d& speeds) {
  command_filter_.reset(speeds);
  speed_filter_.reset(speeds);
  for (int k = 0; k <= kMaxDelay; ++k) delay_line_.col(k) = speeds;
  delay_head_ = 0;
  prior_information_ = params_.prior_weight;
  information_ = prior_information_;
  cross_ = prior_information_ / params_.nominal_time_constant;
  time_constant_ = params_.nominal_time_constant;
  initialized_ = true;
}

double MotorTimeConstantEstimator::update(const Eigen::Vector4d& command, const Eigen::Vector4d& measured_speeds) {
  if (!initialized_) reset(measured_speeds);
  // Ring buffer: delay_head_ is where this sample goes; the one delay samples ago sits behind it.
  delay_line_.col(delay_head_) = command;
  const int delayed = (delay_head_ + kMaxDelay + 1 - params_.command_delay_samples) % (kMaxDelay + 1);
  delay_head_ = (delay_head_ + 1) % (kMaxDelay + 1);
  command_filter_.update(delay_line_.col(delayed));
  speed_filter_.update(measured_speeds);
  const Eigen::Vector4d regressor = command_filter_.value() - speed_filter_.value();  // u_f - n_f
  const double excitation = regressor.squaredNorm();
  if (excitation < 4.0 * params_.min_excitation * params_.min_excitation) return time_constant_;
  information_ = forgetting_ * information_ + excitation;
  prior_information_ *= forgetting_;
  cross_ = forgetting_ * cross_ + regressor.dot(speed_filter_.derivative());
  const double nominal = params_.nominal_time_constant;
  // theta = S / R; a non-positive fit (noise only) means the slowest allowed motor.
  const double theta = cross_ / information_;
  time_constant_ = theta > 0 ? std::clamp(1.0 / theta, params_.min_scale * nominal, params_.max_scale * nominal)
                             : params_.max_scale * nominal;
  return time_constant_;
}

}  // namespace autotrans::indi
