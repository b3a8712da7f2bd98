// The window cost: its gradient, its exact per-sample solution, and what the Huber
// loss buys against corrupted samples.
#include "autotrans/estimator/force_window.hpp"

#include <gtest/gtest.h>

#include <random>

#include "synthetic.hpp"

using namespace autotrans::estimator;

namespace {

Eigen::Vector3d random_vector(std::mt19937_64& random, double scale) {
  std::normal_distribution<double> normal(0.0, scale);
  return Eigen::Vector3d(normal(random), normal(random), normal(random));
}

void expect_gradient_matches_finite_differences(const ForceWindow& window, std::mt19937_64& random) {
  Eigen::VectorXd x(window.dimension()), gradient(window.dimension()), scratch(window.dimension());
  for (int k = 0; k < window.dimension(); ++k) x(k) = std::normal_distribution<double>(0.0, 2.0)(random);
  window.cost(x, gradient);
  Eigen::VectorXd numeric(window.dimension());
  const double h = 1e-6;
  for (int k = 0; k < window.dimension(); ++k) {
    Eigen::VectorXd plus = x, minus = x;
    plus(k) += h;
    minus(k) -= h;
    numeric(k) = (window.cost(plus, scratch) - window.cost(minus, scratch)) / (2 * h);
  }
  EXPECT_LT((numeric - gradient).norm(), 1e-6 * gradient.norm()) << "gradient norm " << gradient.norm();
}

ForceWindowParams window_params() {
  ForceWindowParams p = test_support::estimator_params(test_support::nominal_vehicle()).window;
  p.size = 20;
  return p;
}

}  // namespace

TEST(ForceWindow, GradientMatchesFiniteDifferences) {
  std::mt19937_64 random(5);
  ForceWindowParams params = window_params();
  params.huber_threshold = 0.8;  // random forces put blocks on both sides of the thresholds
  params.regularization_threshold = 0.5;
  params.regularization = 3.0;
  ForceWindow window(params);
  for (int k = 0; k < 30; ++k) {  // wraps around once
    WindowSample s;
    s.quad_acceleration = random_vector(random, 2.0);
    s.payload_acceleration = random_vector(random, 2.0);
    s.cable_direction = (-Eigen::Vector3d::UnitZ() + random_vector(random, 0.3)).normalized();
    s.thrust = Eigen::Vector3d(0, 0, 14) + random_vector(random, 2.0);
    window.push(s);
    if (k == 6) expect_gradient_matches_finite_differences(window, random);  // partly filled
  }
  EXPECT_EQ(window.count(), 20);
  expect_gradient_matches_finite_differences(window, random);
}

TEST(ForceWindow, ExactForcesZeroTheResidualsOfTheirSample) {
  const autotrans::estimator::ExternalForceEstimatorParams p = test_support::estimator_params(test_support::nominal_vehicle());
  ForceWindowParams params = p.window;
  params.size = 1;
  ForceWindow window(params);
  const Eigen::Vector3d rho = Eigen::Vector3d(0.3, -0.2, -1).normalized();
  const Eigen::Vector3d payload_force = Eigen::Vector3d(0.4, 0.1, -0.3);
  const test_support::Truth truth{{0.5, -0.7, -0.49}, payload_force - rho * rho.dot(payload_force)};
  window.push(test_support::window_sample(
      test_support::exact_sample(p, truth, Eigen::Vector3d(1.0, -0.5, 0.3), rho, 3.1), p.propeller.thrust_coefficient));
  const Eigen::Matrix<double, 6, 1> forces = window.exact_forces(0);
  EXPECT_NEAR((forces.head<3>() - truth.quad_force).norm(), 0.0, 1e-12);
  EXPECT_NEAR((forces.tail<3>() - truth.payload_force).norm(), 0.0, 1e-12);
  Eigen::VectorXd gradient(6);
  EXPECT_NEAR(window.cost(Eigen::VectorXd(forces), gradient), 0.0, 1e-24);
  EXPECT_NEAR(gradient.norm(), 0.0, 1e-12);
}
