// The online motor time constant estimate on synthetic data: four first-order
// motors integrated finely (0.1 ms), commands sent at 500 Hz that take effect 1 ms
// later and are held 2 ms (as the simulator applies them), speeds measured 2 ms late
// with 30 rpm of white noise (config/sim.yaml rotor_telemetry).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "autotrans/indi/motor_time_constant_estimator.hpp"

using namespace autotrans::indi;

namespace {

constexpr double kNominal = 0.0333;
constexpr double kRpm = 2.0 * M_PI / 60.0;

struct SyntheticRun {
  double estimate = 0;      // at the end, s
  double information = 0;   // (rad/s)^2
};

// Commands: hover 2100 rad/s plus, per rotor, a random telegraph of +-amplitude
// switching every 20-100 ms. `duration` s at 500 Hz.
SyntheticRun run(double true_time_constant, double amplitude, double duration, double noise_rpm = 30.0,
                 uint64_t seed = 7) {
  MotorTimeConstantEstimatorParams params;
  params.nominal_time_constant = kNominal;
  MotorTimeConstantEstimator estimator(params);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, noise_rpm * kRpm);
  std::uniform_real_distribution<double> hold(0.02, 0.1);
  const double period = 0.002, substep = 1e-4;
  const int substeps = 20;
  Eigen::Vector4d speeds = Eigen::Vector4d::Constant(2100.0), command = speeds, applied = speeds;
  Eigen::Vector4d next_switch = Eigen::Vector4d::Zero(), sign = Eigen::Vector4d(1, -1, 1, -1);
  Eigen::Vector4d delayed_speeds = speeds;  // n(t - 2 ms): the state one sample ago
  estimator.reset(speeds);
  for (int k = 0; k * period < duration; ++k) {
    const double t = k * period;
    // The measurement at t: n(t - 2 ms) with noise.
    Eigen::Vector4d measured = delayed_speeds;
    for (int i = 0; i < 4; ++i) measured(i) += noise(random);
    for (int i = 0; i < 4; ++i) {
      if (t >= next_switch(i)) {
        sign(i) = -sign(i);
        next_switch(i) = t + hold(random);
      }
    }
    const Eigen::Vector4d previous = command;
    command = Eigen::Vector4d::Constant(2100.0) + amplitude * sign;
    estimator.update(command, measured);
    delayed_speeds = speeds;
    // The command acts from t + 1 ms; until then the previous one.
    for (int j = 0; j < substeps; ++j) {
      applied = j < substeps / 2 ? previous : command;
      speeds += (1.0 - std::exp(-substep / true_time_constant)) * (applied - speeds);
    }
  }
  return {estimator.time_constant(), estimator.information()};
}

}  // namespace

// From the nominal prior to the true tau within 2 % after 4 s of excitation, for
// motors half to two and a half times the nominal one.
TEST(MotorTimeConstantEstimator, ConvergesToTheTrueTimeConstantThroughNoiseAndDelay) {
  for (double scale : {0.5, 1.0, 1.75, 2.5}) {
    const double truth = scale * kNominal;
    const SyntheticRun r = run(truth, 40.0, 4.0);
    std::printf("true tau %.4f s: estimate %.5f s (%.2f %%)\n", truth, r.estimate, 100.0 * (r.estimate / truth - 1.0));
    EXPECT_NEAR(r.estimate, truth, 0.02 * truth) << scale;
  }
}

// Five times the telemetry noise (150 rpm, 15.7 rad/s against 40 rad/s of
// excitation) still leaves the mean of five runs within 3 %: the filtered value and
// derivative carry uncorrelated noise, so noise adds scatter rather than bias (the
// difference form would shift 1 - e^{-T/tau} by about sigma^2 / E[phi^2]; header).
TEST(MotorTimeConstantEstimator, HeavyNoiseAddsLittleBias) {
  const double truth = 2.0 * kNominal;
  double sum = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) sum += run(truth, 40.0, 4.0, 150.0, seed).estimate;
  std::printf("150 rpm noise, true tau %.4f s: mean estimate %.5f s\n", truth, sum / 5);
  EXPECT_NEAR(sum / 5, truth, 0.03 * truth);
}

// Without excitation (a constant command) the estimate stays at the prior and no
// information is collected: hover does not erase what a manoeuvre taught.
TEST(MotorTimeConstantEstimator, WithoutExcitationTheEstimateStaysAtThePrior) {
  const SyntheticRun r = run(2.0 * kNominal, 0.0, 3.0);
  EXPECT_DOUBLE_EQ(r.estimate, kNominal);
  EXPECT_DOUBLE_EQ(r.information, 0.0);
}

TEST(MotorTimeConstantEstimator, ValidateNamesTheField) {
  auto rejected = [](const std::string& field, auto spoil) {
    MotorTimeConstantEstimatorParams p;
    spoil(p);
    try {
      MotorTimeConstantEstimator estimator(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(MotorTimeConstantEstimator(MotorTimeConstantEstimatorParams{}));
  rejected("nominal_time_constant", [](MotorTimeConstantEstimatorParams& p) { p.nominal_time_constant = 0; });
  rejected("command_delay_samples", [](MotorTimeConstantEstimatorParams& p) { p.command_delay_samples = 9; });
  rejected("forgetting_time", [](MotorTimeConstantEstimatorParams& p) { p.forgetting_time = -1; });
  rejected("min_excitation", [](MotorTimeConstantEstimatorParams& p) { p.min_excitation = -1; });
  rejected("prior_weight", [](MotorTimeConstantEstimatorParams& p) { p.prior_weight = 0; });
  rejected("min_scale", [](MotorTimeConstantEstimatorParams& p) { p.min_scale = 1.5; });
  rejected("max_scale", [](MotorTimeConstantEstimatorParams& p) { p.max_scale = 0.5; });
}
