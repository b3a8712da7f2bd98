// The estimator on synthetic measurements that satisfy the dynamics exactly.
#include "autotrans/estimator/external_force_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "synthetic.hpp"

using namespace autotrans::estimator;
using test_support::Truth;

namespace {

// f_L along world x stays orthogonal to a cable swinging in the y-z plane.
const Truth kTruth{{0.3, -0.2, -0.49}, {0.4, 0.0, 0.0}};

// Payload force orthogonal to rho.
Truth with_payload_force(const Eigen::Vector3d& rho, const Eigen::Vector3d& force) {
  Truth truth = kTruth;
  truth.payload_force = force - rho * rho.dot(force);
  return truth;
}

// Motion at sample k (100 Hz): swinging cable, accelerating quadrotor, varying tension.
struct Motion {
  Eigen::Vector3d quad_acceleration, cable_direction;
  double tension;
};
Motion motion(int k, bool swing) {
  const double t = 0.01 * k;
  Motion m;
  m.quad_acceleration = Eigen::Vector3d(1.5 * std::sin(2.0 * t), -0.8 * std::cos(1.3 * t), 0.5 * std::sin(3.1 * t));
  m.cable_direction = swing ? Eigen::Vector3d(0.0, 0.35 * std::sin(2.2 * t), -1.0 + 0.1 * std::cos(1.7 * t)).normalized()
                            : Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
  m.tension = 2.8 + 0.6 * std::sin(1.1 * t);
  return m;
}

double error(const ExternalForces& estimate, const Truth& truth) {
  return std::sqrt((estimate.quad - truth.quad_force).squaredNorm() + (estimate.payload - truth.payload_force).squaredNorm());
}

}  // namespace

TEST(ExternalForceEstimator, ExactMeasurementsOfASwingingCableGiveBothForces) {
  const ExternalForceEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
  ExternalForceEstimator estimator(params);
  for (int k = 0; k < 60; ++k) {
    const Motion m = motion(k, true);
    estimator.update_filtered(test_support::window_sample(
        test_support::exact_sample(params, kTruth, m.quad_acceleration, m.cable_direction, m.tension),
        params.propeller.thrust_coefficient));
  }
  EXPECT_LT(error(estimator.estimate(), kTruth), 1e-4);
  EXPECT_EQ(estimator.last_result().status, autotrans::optim::LbfgsStatus::kConverged);
}

TEST(ExternalForceEstimator, ExactMeasurementsThroughTheFiltersGiveBothForces) {
  const ExternalForceEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
  ExternalForceEstimator estimator(params);
  // Fixed cable direction: the residuals are linear in a_Q, a_L and t, so the
  // (linear, unit DC gain) filters keep the measurements exact for constant forces.
  const Truth truth = with_payload_force(motion(0, false).cable_direction, Eigen::Vector3d(0.25, 0.4, -0.1));
  ASSERT_GT(truth.payload_force.norm(), 0.3);
  for (int k = 0; k < 150; ++k) {
    const Motion m = motion(k, false);
    estimator.update(test_support::exact_sample(params, truth, m.quad_acceleration, m.cable_direction, m.tension));
  }
  EXPECT_LT(error(estimator.estimate(), truth), 1e-4);
  EXPECT_NEAR(estimator.estimate().payload.dot(motion(0, false).cable_direction), 0.0, 1e-4);
}

TEST(ExternalForceEstimator, HuberLossRejectsCorruptedSamplesLeastSquaresDoesNot) {
  const ExternalForceEstimatorParams robust_params = test_support::estimator_params(test_support::nominal_vehicle());
  ExternalForceEstimatorParams least_squares_params = robust_params;
  least_squares_params.window.huber_threshold = 1e9;
  least_squares_params.window.regularization_threshold = 1e9;
  ExternalForceEstimator robust(robust_params), least_squares(least_squares_params);
  const std::set<int> corrupted = {24, 31, 36};  // 3 of the last 20 samples
  for (int k = 0; k < 40; ++k) {
    const Motion m = motion(k, true);
    WindowSample sample = test_support::window_sample(
        test_support::exact_sample(robust_params, kTruth, m.quad_acceleration, m.cable_direction, m.tension),
        robust_params.propeller.thrust_coefficient);
    if (corrupted.count(k)) {  // accelerometer glitches
      sample.quad_acceleration += Eigen::Vector3d(6.0, 0.0, 12.0);
      sample.payload_acceleration += Eigen::Vector3d(0.0, -9.0, 0.0);
    }
    robust.update_filtered(sample);
    least_squares.update_filtered(sample);
  }
  const double robust_error = error(robust.estimate(), kTruth), least_squares_error = error(least_squares.estimate(), kTruth);
  std::printf("3 corrupted samples of 20: estimate error Huber %.2e N, least squares %.3f N\n", robust_error,
              least_squares_error);
  EXPECT_GT(least_squares_error, 1.0);
  // Huber bounds each outlier's pull: about d / (clean samples) per outlier, 3 x 0.1 / 17 here.
  EXPECT_LT(robust_error, 0.05);
  EXPECT_LT(robust_error, 0.02 * least_squares_error);
}

TEST(ExternalForceEstimator, ValidateNamesTheField) {
  const ExternalForceEstimatorParams good = test_support::estimator_params(test_support::nominal_vehicle());
  EXPECT_NO_THROW(good.validate());
  auto expect_rejected = [&](const std::string& field, const std::function<void(ExternalForceEstimatorParams&)>& spoil) {
    ExternalForceEstimatorParams p = good;
    spoil(p);
    try {
      ExternalForceEstimator estimator(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_rejected("quad_mass", [](auto& p) { p.window.quad_mass = 0; });
  expect_rejected("payload_mass", [](auto& p) { p.window.payload_mass = -1; });
  expect_rejected("gravity", [](auto& p) { p.window.gravity = 0; });
  expect_rejected("size", [](auto& p) { p.window.size = 0; });
  expect_rejected("huber_threshold", [](auto& p) { p.window.huber_threshold = 0; });
  expect_rejected("regularization", [](auto& p) { p.window.regularization = -1; });
  expect_rejected("regularization_threshold", [](auto& p) { p.window.regularization_threshold = 0; });
  expect_rejected("thrust_coefficient", [](auto& p) { p.propeller.thrust_coefficient = 0; });
  expect_rejected("cutoff_hz", [](auto& p) { p.filter.cutoff_hz = 60; });
  expect_rejected("memory", [](auto& p) { p.solver.memory = 0; });
}
