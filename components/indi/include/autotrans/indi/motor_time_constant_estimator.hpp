// Online estimate of the motors' first-order time constant tau_m from the rotor
// speed commands and the measured rotor speeds (one tau shared by the four motors):
//     n_dot = (n_cmd - n) / tau_m.
// Both signals go through the same second-order Butterworth (butterworth.hpp), the
// command first delayed by its total delay to the measurement (whole samples), so that
//     n_dot_f = theta (u_f - n_f),   theta = 1 / tau_m,
// holds for the filtered signals as it does for the raw ones (the filter is linear
// and time invariant). theta is the exponentially weighted least-squares fit over
// the four rotors (a scalar recursive least squares, forgetting time T_f):
//     R <- l R + sum_i phi_i^2,  S <- l S + sum_i phi_i y_i,  theta = S / R,
//     phi = u_f - n_f,  y = n_dot_f,  l = exp(-T / T_f),
// started from the prior 1 / tau_nominal with weight R_0 = prior_weight, in
// (rad/s)^2 like R (default: 100 samples at the minimum excitation), decaying as
// the data's weight does. Why the
// filtered form: the telemetry noise e enters the regressor phi and the regressand
// y. In the difference form (n[k+1] - n[k] against u - n[k], parameter 1 - e^{-T/tau})
// they share e[k] and the fit is biased by about sigma^2 / E[phi^2] (by this formula
// +40 % on 1 - e^{-T/tau} at 30 rpm noise, 20 rad/s RMS excitation, tau 33 ms). For a stationary filtered noise the value and its
// derivative at the same instant are uncorrelated (E[x x_dot] = d/dt E[x^2] / 2 = 0;
// for the Tustin derivative of the direct form II state, exactly), so this fit is
// unbiased. Samples with too little excitation (RMS of phi over the rotors below
// min_excitation) are skipped, so hover does not forget what a manoeuvre taught.
// The estimate is clamped to [min_scale, max_scale] tau_nominal.
// No allocation per sample.
#pragma once

#include <Eigen/Core>

#include "autotrans/indi/butterworth.hpp"

namespace autotrans::indi {

struct MotorTimeConstantEstimatorParams {
  double nominal_time_constant = 0.0333;  // tau_m of the model, s: the prior
  ButterworthParams filter;               // on commands and measured speeds; sample_rate_hz = update rate
  // From sending a command to the measured speed it moves, in samples, [0, 8]: the
  // telemetry delay (2 ms) plus the command's latency and hold (the simulator applies
  // it from its next 1 ms step, held 2 ms: centre 2 ms after sending): 4 ms at 500 Hz.
  // One sample too few biases tau_hat by one sample period (+2 ms).
  int command_delay_samples = 2;
  double forgetting_time = 2.0;           // T_f, s, > 0
  double min_excitation = 5.0;            // rad/s, RMS over rotors of u_f - n_f below which a sample is skipped
  double prior_weight = 1e4;              // R_0, (rad/s)^2, > 0
  double min_scale = 0.25;                // clamp of the estimate, x nominal, in (0, 1]
  double max_scale = 4.0;                 // >= 1
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class MotorTimeConstantEstimator {
 public:
  static constexpr int kMaxDelay = 8;

  explicit MotorTimeConstantEstimator(const MotorTimeConstantEstimatorParams& params);

  // Back to the prior; filters at steady state on these speeds.
  void reset(const Eigen::Vector4d& speeds);
  // One sample: the rotor speed commands sent at this sample (rad/s) and the latest
  // measured rotor speeds (rad/s). Returns the estimate, s.
  double update(const Eigen::Vector4d& command, const Eigen::Vector4d& measured_speeds);

  double time_constant() const { return time_constant_; }
  // sum of the weights of the samples used (R without the prior), (rad/s)^2
  double information() const { return information_ - prior_information_; }
  const MotorTimeConstantEstimatorParams& params() const { return params_; }

 private:
  MotorTimeConstantEstimatorParams params_;
  ButterworthFilter<4> command_filter_, speed_filter_;
  Eigen::Matrix<double, 4, kMaxDelay + 1> delay_line_;  // column k: the command k samples ago
  int delay_head_ = 0;
  double forgetting_ = 1;
  double information_ = 0, cross_ = 0;  // R and S
  double prior_information_ = 0;        // prior R_0 decayed with R, so information() counts only data
  double time_constant_ = 0;
  bool initialized_ = false;
};

}  // namespace autotrans::indi
