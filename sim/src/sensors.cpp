#include "autotrans/sim/sensors.hpp"

#include <cmath>

namespace autotrans::sim {

ImuModel::ImuModel(const ImuNoise& noise, uint64_t seed) : noise_(noise), random_(seed) {}

Eigen::Vector3d ImuModel::gaussian() {
  return Eigen::Vector3d(normal_(random_), normal_(random_), normal_(random_));
}

ImuReading ImuModel::sample(const Eigen::Vector3d& true_rates, const Eigen::Vector3d& true_specific_force) {
  const double dt = 1.0 / noise_.rate_hz;
  gyro_bias_ += noise_.gyro_bias_walk * std::sqrt(dt) * gaussian();
  accel_bias_ += noise_.accel_bias_walk * std::sqrt(dt) * gaussian();
  ImuReading reading;
  reading.angular_velocity = true_rates + gyro_bias_ + noise_.gyro_noise_density * std::sqrt(noise_.rate_hz) * gaussian();
  reading.linear_acceleration =
      true_specific_force + accel_bias_ + noise_.accel_noise_density * std::sqrt(noise_.rate_hz) * gaussian();
  return reading;
}

}  // namespace autotrans::sim
