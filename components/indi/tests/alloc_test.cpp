// No heap allocation in the per-sample updates: IndiController::update (with its
// motor time constant estimator),
// RatePid::update and ExternalForceEstimator::update. This file and the sources of autotrans_indi,
// autotrans_estimator and autotrans_optim are compiled with EIGEN_RUNTIME_NO_MALLOC
// and assertions on, so any Eigen allocation while malloc is forbidden aborts.
#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/estimator/external_force_estimator.hpp"
#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/indi/rate_pid.hpp"

namespace {

autotrans::indi::PropellerParams propeller() {
  const double rpm = 2 * M_PI / 60;  // config/vehicle.yaml
  return {8.98132e-9 / (rpm * rpm), 1.3e-10 / (rpm * rpm), 0.26, M_PI / 4, 2e-5, 0.0333, 1200 * rpm, 45000 * rpm};
}

// Sum of the rotor speeds over 1000 updates of `update(command)` with malloc forbidden;
// the yaw-rate command of +-5 rad/s saturates the allocation.
template <class Update>
double sum_of_speeds_without_malloc(Update update) {
  autotrans::indi::RateCommand command;
  command.collective_thrust = 14.06;
  double sum = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 1000; ++k) {
    command.body_rates = Eigen::Vector3d(0.3 * std::sin(0.01 * k), 0.1, k % 200 < 100 ? 5.0 : -5.0);
    sum += update(command).allocation.rotor_speeds.sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  return sum;
}

}  // namespace

TEST(Allocation, GuardIsLive) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(100);
        v.setZero();
      },
      "");
}

// Defaults (tau estimated, slow motors compensated) and the paper's form.
class IndiUpdate : public ::testing::TestWithParam<bool> {};

TEST_P(IndiUpdate, AllocatesNothing) {
  autotrans::indi::IndiParams params;
  params.loop.inertia = Eigen::Vector3d(2.64e-3, 2.64e-3, 4.96e-3).asDiagonal();
  params.loop.propeller = propeller();
  if (GetParam()) {
    params.compensate_motor_lag = false;
    params.estimate_time_constant = false;
  }
  autotrans::indi::IndiController controller(params);
  const double sum = sum_of_speeds_without_malloc([&](const autotrans::indi::RateCommand& command) {
    return controller.update(command, Eigen::Vector3d(0.01, -0.02, 0.0), Eigen::Vector4d::Constant(2070.0));
  });
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(sum, 1000 * 4 * propeller().min_speed);
}

INSTANTIATE_TEST_SUITE_P(Allocation, IndiUpdate, ::testing::Bool());

TEST(Allocation, RatePidUpdateAllocatesNothing) {
  autotrans::indi::RatePidParams params;
  params.loop.inertia = Eigen::Vector3d(2.64e-3, 2.64e-3, 4.96e-3).asDiagonal();
  params.loop.propeller = propeller();
  params.gains.i = Eigen::Vector3d(60, 60, 60);
  params.gains.d = Eigen::Vector3d(0.02, 0.02, 0.0);
  autotrans::indi::RatePid controller(params);
  const double sum = sum_of_speeds_without_malloc([&](const autotrans::indi::RateCommand& command) {
    return controller.update(command, Eigen::Vector3d(0.01, -0.02, 0.0));
  });
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(sum, 1000 * 4 * propeller().min_speed);
}

TEST(Allocation, EstimatorUpdateAllocatesNothing) {
  autotrans::estimator::ExternalForceEstimatorParams params;
  params.window.quad_mass = 1.150;
  params.window.payload_mass = 0.283;
  params.propeller = propeller();
  autotrans::estimator::ExternalForceEstimator estimator(params);
  autotrans::estimator::ForceSample sample;
  int iterations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 300; ++k) {
    const double weight = 1.433 * 9.81 + (k >= 100 ? 0.49 : 0.0);
    sample.rotor_speeds.setConstant(std::sqrt(weight / (4 * params.propeller.thrust_coefficient)));
    sample.quad_acceleration = Eigen::Vector3d(0.2 * std::sin(0.1 * k), 0.0, 0.0);  // f_Q x follows m_Q a_Q x
    estimator.update(sample);
    iterations += estimator.last_result().iterations;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(iterations, 300);  // the solver really ran
  EXPECT_NEAR(estimator.estimate().quad.z() + estimator.estimate().payload.z(), -0.49, 1e-3);
}
