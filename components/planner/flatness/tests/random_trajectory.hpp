#pragma once
// Test helper: a random degree-7 polynomial payload trajectory (and a random
// degree-7 yaw polynomial) with exact derivatives, for checking the flatness map
// against numerical differentiation in time.
#include <Eigen/Core>
#include <array>
#include <random>

#include "autotrans/planner/flatness.hpp"

namespace autotrans::planner::testing {

class RandomTrajectory {
 public:
  // Coefficient k is uniform in [-scale, scale] / k!, so on t in [0, 1] every
  // derivative stays of order scale * e.
  RandomTrajectory(unsigned seed, double scale) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    double factorial = 1.0;
    for (int k = 0; k < kCoefficients; ++k) {
      if (k > 0) factorial *= k;
      for (int axis = 0; axis < 3; ++axis) coefficients_[k][axis] = scale * uniform(rng) / factorial;
      yaw_coefficients_[k] = 3.0 * uniform(rng) / factorial;
    }
  }

  // d^order/dt^order of the position polynomial at t.
  Eigen::Vector3d derivative(double t, int order) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = order; k < kCoefficients; ++k) sum += falling(k, order) * power(t, k - order) * coefficients_[k];
    return sum;
  }

  double yaw_derivative(double t, int order) const {
    double sum = 0.0;
    for (int k = order; k < kCoefficients; ++k) sum += falling(k, order) * power(t, k - order) * yaw_coefficients_[k];
    return sum;
  }

  PayloadDerivatives sample(double t) const {
    PayloadDerivatives d;
    d.position = derivative(t, 0);
    d.velocity = derivative(t, 1);
    d.acceleration = derivative(t, 2);
    d.jerk = derivative(t, 3);
    d.snap = derivative(t, 4);
    d.crackle = derivative(t, 5);
    d.yaw = yaw_derivative(t, 0);
    d.yaw_rate = yaw_derivative(t, 1);
    return d;
  }

 private:
  static constexpr int kCoefficients = 8;
  static double falling(int k, int order) {  // k (k-1) ... (k-order+1)
    double product = 1.0;
    for (int i = 0; i < order; ++i) product *= k - i;
    return product;
  }
  static double power(double t, int exponent) {
    double product = 1.0;
    for (int i = 0; i < exponent; ++i) product *= t;
    return product;
  }
  std::array<Eigen::Vector3d, kCoefficients> coefficients_;
  std::array<double, kCoefficients> yaw_coefficients_{};
};

}  // namespace autotrans::planner::testing
