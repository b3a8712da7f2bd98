// The Butterworth filter against the continuous prototype it discretises, by its
// formulas and by running signals through it.
#include "autotrans/indi/butterworth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

using namespace autotrans::indi;

namespace {

const ButterworthParams kParams{10.0, 500.0};

// The continuous prototype at the prewarped frequency: H_d(e^{jwT}) = H(j K tan(wT/2)).
std::complex<double> analytic_response(double frequency_hz, const ButterworthParams& p) {
  const double cutoff = 2 * M_PI * p.cutoff_hz;
  const double k = cutoff / std::tan(cutoff / (2 * p.sample_rate_hz));
  const double warped = k * std::tan(M_PI * frequency_hz / p.sample_rate_hz) / cutoff;  // Omega / w_c
  return 1.0 / std::complex<double>(1 - warped * warped, M_SQRT2 * warped);
}

struct Measured {
  std::complex<double> value, derivative;  // gain e^{j phase} of output vs input sin
};

// Runs sin(2 pi f t) through the filter for 2 s, then fits the last 1 s (whole periods).
Measured run_sine(double frequency_hz) {
  ButterworthFilter<1> filter(kParams);
  const int warmup = 1000, fit = 500;
  std::complex<double> value(0, 0), derivative(0, 0);
  for (int k = 0; k < warmup + fit; ++k) {
    const double phase = 2 * M_PI * frequency_hz * k / kParams.sample_rate_hz;
    filter.update(Eigen::Matrix<double, 1, 1>(std::sin(phase)));
    if (k < warmup) continue;
    // y = A sin + B cos = G sin(. + phi): A = G cos phi, B = G sin phi
    value += 2.0 / fit * filter.value()(0) * std::complex<double>(std::sin(phase), std::cos(phase));
    derivative += 2.0 / fit * filter.derivative()(0) * std::complex<double>(std::sin(phase), std::cos(phase));
  }
  return {value, derivative};
}

}  // namespace

TEST(Butterworth, DcGainIsOne) {
  const ButterworthCoefficients c = ButterworthCoefficients::design(kParams);
  EXPECT_NEAR(std::abs(c.response(0) - 1.0), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(c.derivative_response(0)), 0.0, 1e-12);
  ButterworthFilter<3> filter(kParams);
  const Eigen::Vector3d input(1.5, -2.0, 300.0);
  for (int k = 0; k < 2000; ++k) filter.update(input);
  EXPECT_NEAR((filter.value() - input).norm(), 0.0, 1e-9);
  EXPECT_NEAR(filter.derivative().norm(), 0.0, 1e-9);
}

TEST(Butterworth, MinusThreeDecibelsAndMinusNinetyDegreesAtTheCutoff) {
  const ButterworthCoefficients c = ButterworthCoefficients::design(kParams);
  EXPECT_NEAR(std::abs(c.response(kParams.cutoff_hz)), 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(std::arg(c.response(kParams.cutoff_hz)), -M_PI / 2, 1e-6);
  const Measured measured = run_sine(kParams.cutoff_hz);
  EXPECT_NEAR(std::abs(measured.value), 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(std::arg(measured.value), -M_PI / 2, 1e-6);
}

TEST(Butterworth, GainAndPhaseMatchTheWarpedPrototypeAtEveryFrequency) {
  const ButterworthCoefficients c = ButterworthCoefficients::design(kParams);
  for (double f : {1.0, 5.0, 10.0, 25.0, 50.0, 100.0}) {
    const std::complex<double> expected = analytic_response(f, kParams);
    EXPECT_NEAR(std::abs(c.response(f) - expected), 0.0, 1e-9) << f << " Hz";
    const Measured measured = run_sine(f);
    EXPECT_NEAR(std::abs(measured.value), std::abs(expected), 1e-6) << f << " Hz";
    EXPECT_NEAR(std::arg(measured.value), std::arg(expected), 1e-6) << f << " Hz";
  }
}

TEST(Butterworth, DerivativeIsTheTustinDerivativeOfTheFilteredValue) {
  const ButterworthCoefficients c = ButterworthCoefficients::design(kParams);
  const double k = 2 * kParams.sample_rate_hz;  // 2 / T
  for (double f : {1.0, 5.0, 10.0, 25.0}) {
    // D = j (2/T) tan(w T / 2) H (about j w H well below Nyquist)
    const std::complex<double> expected(0, k * std::tan(M_PI * f / kParams.sample_rate_hz));
    const Measured measured = run_sine(f);
    EXPECT_NEAR(std::abs(measured.derivative - expected * measured.value), 0.0, 1e-6 * std::abs(expected)) << f;
    EXPECT_NEAR(std::abs(c.derivative_response(f) - expected * c.response(f)), 0.0, 1e-9 * std::abs(expected)) << f;
  }
  // Relative gain error (w T)^2 / 12: 1.3e-5 at 1 Hz, 1.3e-3 at 10 Hz.
  EXPECT_NEAR(std::abs(c.derivative_response(1.0) / c.response(1.0)) / (2 * M_PI) - 1.0, 1.316e-5, 1e-7);
  EXPECT_NEAR(std::abs(c.derivative_response(10.0) / c.response(10.0)) / (2 * M_PI * 10) - 1.0, 1.316e-3, 1e-5);
  // No gain at Nyquist, where a finite difference has its largest gain 2 fs.
  EXPECT_NEAR(std::abs(c.derivative_response(0.5 * kParams.sample_rate_hz)), 0.0, 1e-9);
}

TEST(Butterworth, RampLagsByTheDocumentedDelayAndItsSlopeIsExact) {
  const ButterworthCoefficients c = ButterworthCoefficients::design(kParams);
  const double cutoff = 2 * M_PI * kParams.cutoff_hz, half = cutoff / (2 * kParams.sample_rate_hz);
  const double documented = std::sqrt(2.0) / cutoff * half / std::tan(half);
  EXPECT_NEAR(c.low_frequency_delay(), documented, 1e-12);
  EXPECT_NEAR(documented, 0.02248, 1e-5);
  ButterworthFilter<1> filter(kParams);
  const double slope = 3.0;  // units per second
  double t = 0;
  for (int k = 0; k < 3000; ++k) {
    t = k / kParams.sample_rate_hz;
    filter.update(Eigen::Matrix<double, 1, 1>(slope * t));
  }
  EXPECT_NEAR(t - filter.value()(0) / slope, documented, 1e-9);
  EXPECT_NEAR(filter.derivative()(0), slope, 1e-9);
}

TEST(Butterworth, DerivativeOfWhiteNoiseIsFarBelowAFiniteDifference) {
  ButterworthFilter<1> filter(kParams);
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  double previous = 0, filtered_sum = 0, difference_sum = 0;
  const int samples = 200000;
  for (int k = 0; k < samples; ++k) {
    const double x = normal(random);
    filter.update(Eigen::Matrix<double, 1, 1>(x));
    filtered_sum += filter.derivative()(0) * filter.derivative()(0);
    difference_sum += std::pow((x - previous) * kParams.sample_rate_hz, 2);
    previous = x;
  }
  const double filtered = std::sqrt(filtered_sum / samples), difference = std::sqrt(difference_sum / samples);
  // finite difference: sqrt(2) fs = 707 per unit noise; the filtered derivative: 12.7 (1.8 % of it)
  EXPECT_NEAR(difference, std::sqrt(2.0) * kParams.sample_rate_hz, 5.0);
  EXPECT_NEAR(filtered, 12.69, 0.2);  // sqrt(sum of the squared impulse response)
  EXPECT_LT(filtered, 0.02 * difference) << "filtered " << filtered << " vs finite difference " << difference;
}

TEST(Butterworth, ResetStartsAtSteadyState) {
  ButterworthFilter<4> filter(kParams);
  EXPECT_FALSE(filter.initialized());
  const Eigen::Vector4d speeds(2000, 2100, 1900, 2050);
  filter.reset(speeds);
  EXPECT_TRUE(filter.initialized());
  for (int k = 0; k < 10; ++k) filter.update(speeds);
  EXPECT_NEAR((filter.value() - speeds).norm(), 0.0, 1e-9);
  EXPECT_NEAR(filter.derivative().norm(), 0.0, 1e-9);
}
