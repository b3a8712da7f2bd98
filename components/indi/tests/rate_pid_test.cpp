// The baseline rate PID (rate_pid.hpp) term by term, each against its formula.
#include "autotrans/indi/rate_pid.hpp"

#include <gtest/gtest.h>

#include "test_vehicle.hpp"

using namespace autotrans::indi;

namespace {

RatePidParams params_with(const RatePidGains& gains) {
  RatePidParams params;
  params.loop = test_support::rate_loop_of(test_support::nominal_vehicle());
  params.gains = gains;
  return params;
}

RateCommand hover_command(const Eigen::Vector3d& rates) {
  const autotrans::vehicle::Vehicle v = test_support::nominal_vehicle();
  RateCommand command;
  command.collective_thrust = (v.quad_mass + v.payload_mass) * v.gravity;
  command.body_rates = rates;
  return command;
}

// The commanded angular acceleration J^-1 (tau_c - omega x J omega) of an update.
Eigen::Vector3d commanded_acceleration(const RatePid& pid, const RotorCommand& out) {
  const Eigen::Matrix3d& J = pid.params().loop.inertia;
  const Eigen::Vector3d w = pid.filtered_rates();
  return J.inverse() * (out.demanded_wrench.tail<3>() - w.cross(J * w));
}

}  // namespace

TEST(RatePid, ProportionalAndFeedForwardTermsOnAStepHaveNoDerivativeKick) {
  RatePidGains gains;
  gains.p = Eigen::Vector3d(20, 25, 10);
  gains.d = Eigen::Vector3d(0.05, 0.05, 0.05);
  gains.feedforward = Eigen::Vector3d(0.5, 0.5, 0.2);
  RatePid pid(params_with(gains));
  pid.reset(Eigen::Vector3d::Zero());
  // The reference steps; the measurement does not move, so D (on the measurement) is 0.
  RateCommand command = hover_command(Eigen::Vector3d(1.0, -0.5, 0.3));
  command.angular_acceleration = Eigen::Vector3d(2, 0, -1);
  const RotorCommand out = pid.update(command, Eigen::Vector3d::Zero());
  const Eigen::Vector3d expected =
      gains.p.cwiseProduct(command.body_rates) + gains.feedforward.cwiseProduct(command.body_rates) +
      command.angular_acceleration;
  EXPECT_LT((commanded_acceleration(pid, out) - expected).norm(), 1e-9);
}

TEST(RatePid, IntegratorSumsKiETAndStopsAtItsLimit) {
  RatePidGains gains;
  gains.i = Eigen::Vector3d(50, 50, 50);
  gains.integral_limit = Eigen::Vector3d(4, 4, 4);
  RatePid pid(params_with(gains));
  pid.reset(Eigen::Vector3d::Zero());
  const RateCommand command = hover_command(Eigen::Vector3d(0.02, -0.01, 0.0));
  for (int k = 0; k < 100; ++k) pid.update(command, Eigen::Vector3d::Zero());
  // 100 steps of T = 2 ms: I = K_i e 0.2 s, below the limit.
  EXPECT_NEAR(pid.integrator().x(), 50 * 0.02 * 0.2, 1e-12);
  EXPECT_NEAR(pid.integrator().y(), 50 * -0.01 * 0.2, 1e-12);
  for (int k = 0; k < 10000; ++k) pid.update(command, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(pid.integrator().x(), 4.0);
  EXPECT_DOUBLE_EQ(pid.integrator().y(), -4.0);
  EXPECT_DOUBLE_EQ(pid.integrator().z(), 0.0);
}

TEST(RatePid, SaturatedAxesDoNotWindUpButUnwind) {
  RatePidGains gains;
  gains.i = Eigen::Vector3d(50, 50, 50);
  gains.integral_limit = Eigen::Vector3d(1e3, 1e3, 1e3);
  RatePid pid(params_with(gains));
  pid.reset(Eigen::Vector3d::Zero());
  // A roll rate demand far beyond the rotors: the allocation scales roll/pitch down.
  const RateCommand huge = hover_command(Eigen::Vector3d(300, 0, 0));
  const RotorCommand first = pid.update(huge, Eigen::Vector3d::Zero());
  ASSERT_LT(first.allocation.roll_pitch_scale, 1.0);
  const double after_first = pid.integrator().x();  // integrated once, before the limit was known
  EXPECT_NEAR(after_first, 50 * 300 * 0.002, 1e-9);
  for (int k = 0; k < 200; ++k) pid.update(huge, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(pid.integrator().x(), after_first);
  // The error reverses: the integrator moves back towards zero even while limited.
  const RateCommand reverse = hover_command(Eigen::Vector3d(-300, 0, 0));
  pid.update(reverse, Eigen::Vector3d::Zero());
  EXPECT_LT(pid.integrator().x(), after_first);
}

TEST(RatePid, DerivativeActsOnTheFilteredMeasuredAcceleration) {
  RatePidGains gains;
  gains.p = Eigen::Vector3d::Constant(1e-9);  // P out of the way
  gains.d = Eigen::Vector3d(0.1, 0.2, 0.3);
  RatePid pid(params_with(gains));
  pid.reset(Eigen::Vector3d::Zero());
  // Gyro ramps at (5, -2, 1) rad/s^2 for 1 s: the Butterworth derivative is exact on
  // a ramp and the first-order low-pass (8 ms) has settled, so D = -K_d (5, -2, 1).
  const Eigen::Vector3d slope(5, -2, 1);
  RotorCommand out;
  for (int k = 1; k <= 500; ++k) out = pid.update(hover_command(Eigen::Vector3d::Zero()), slope * (k * 0.002));
  const Eigen::Vector3d expected = -gains.d.cwiseProduct(slope);
  EXPECT_LT((commanded_acceleration(pid, out) - expected).norm(), 1e-6);
}

TEST(RatePid, RejectsNegativeGainsNamingTheField) {
  RatePidGains gains;
  gains.i = Eigen::Vector3d(-1, 0, 0);
  try {
    RatePid pid(params_with(gains));
    FAIL() << "accepted a negative integral gain";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("pid i"), std::string::npos) << error.what();
  }
}
