// Sensor models of the simulator: what a real vehicle's sensors would report.
//
// Noise follows the usual continuous-time specification: a white-noise density N
// (unit/sqrt(Hz)) sampled at rate f gives a per-sample standard deviation N sqrt(f);
// a bias random walk of density B (unit/s/sqrt(Hz)) changes by B sqrt(dt) per
// sample. Latency is a delay line of whole simulation steps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <random>

namespace autotrans::sim {

struct ImuNoise {
  double rate_hz = 400;
  double gyro_noise_density = 0;    // rad/s/sqrt(Hz)
  double gyro_bias_walk = 0;        // rad/s^2/sqrt(Hz)
  double accel_noise_density = 0;   // m/s^2/sqrt(Hz)
  double accel_bias_walk = 0;       // m/s^3/sqrt(Hz)
};

struct ImuReading {
  Eigen::Vector3d angular_velocity;     // rad/s, sensor frame
  Eigen::Vector3d linear_acceleration;  // specific force, m/s^2, sensor frame
};

class ImuModel {
 public:
  ImuModel(const ImuNoise& noise, uint64_t seed);
  // true_rates and true_specific_force in the sensor frame.
  ImuReading sample(const Eigen::Vector3d& true_rates, const Eigen::Vector3d& true_specific_force);
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }

 private:
  Eigen::Vector3d gaussian();
  ImuNoise noise_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
};

// A fixed delay of `steps` samples: push the newest, read the one `steps` old.
template <class T>
class DelayLine {
 public:
  explicit DelayLine(size_t steps = 0) : steps_(steps) {}
  // Returns the value pushed `steps` calls ago (the oldest one until then).
  T push(const T& value) {
    buffer_.push_back(value);
    while (buffer_.size() > steps_ + 1) buffer_.pop_front();
    return buffer_.front();
  }

 private:
  size_t steps_;
  std::deque<T> buffer_;
};

}  // namespace autotrans::sim
