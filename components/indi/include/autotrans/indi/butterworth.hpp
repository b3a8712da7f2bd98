// Second-order Butterworth low-pass filter and the time derivative of its output,
// for vector signals sampled at a fixed rate. Used identically on the gyro and the
// rotor speeds (INDI) and on the estimator's inputs, so all filtered signals share
// one phase lag.
//
// Continuous prototype, cut-off w_c = 2 pi cutoff_hz (rad/s):
//     H(s) = w_c^2 / (s^2 + sqrt(2) w_c s + w_c^2).
// Discretised by the bilinear transform with prewarping at the cut-off,
//     s = K (1 - z^-1) / (1 + z^-1),   K = w_c / tan(w_c T / 2),   T = 1 / sample_rate_hz,
// so H_d(e^{j w T}) = H(j K tan(w T / 2)): the response at the cut-off is exactly
// -3 dB (|H| = 1/sqrt 2) and -90 degrees, and DC gain is exactly 1.
//
// Derivative: the filter also outputs d/dt of its output, the Tustin (trapezoidal)
// derivative of the filtered value, d[k] + d[k-1] = (2/T) (y[k] - y[k-1]), i.e.
//     D_d(z) = (2/T) (1 - z^-1)/(1 + z^-1) H_d(z) = w_c^2 (2/T) (1 - z^-2) / den(z),
// D_d/H_d = j (2/T) tan(w T / 2): exact for ramps, relative gain error (w T)^2 / 12
// (0.13 % at 10 Hz, 500 Hz). It is computed from the filter's own state (direct
// form II), so it costs three multiply-adds and is exactly in phase with the
// filtered value: value and derivative have the same group delay. That delay at low
// frequency is
//     -d phase / d w |_{w=0} = sqrt(2) / w_c * (w_c T / 2) / tan(w_c T / 2)
// (22.5 ms at 10 Hz and 500 Hz). The zero at z = -1 gives zero gain at the Nyquist
// frequency, so sample noise is not amplified the way a raw finite difference
// amplifies it (gain 2/T there).
#pragma once

#include <Eigen/Core>
#include <complex>

namespace autotrans::indi {

struct ButterworthParams {
  double cutoff_hz = 10.0;        // -3 dB frequency, Hz; below sample_rate_hz / 2
  double sample_rate_hz = 500.0;  // rate at which update() is called, Hz
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// Direct-form coefficients, denominator normalised: 1 + a1 z^-1 + a2 z^-2.
struct ButterworthCoefficients {
  double b0 = 0, b1 = 0, b2 = 0;  // low-pass numerator
  double a1 = 0, a2 = 0;          // shared denominator
  double derivative_gain = 0;     // d: derivative numerator d (1 - z^-2), 1/s
  double sample_rate_hz = 0;

  static ButterworthCoefficients design(const ButterworthParams& params);
  // H_d(e^{j 2 pi f T}) of the low-pass and of the derivative output.
  std::complex<double> response(double frequency_hz) const;
  std::complex<double> derivative_response(double frequency_hz) const;
  // Group delay at DC, s (formula in the file header).
  double low_frequency_delay() const;
};

// Filters a fixed-size vector signal element-wise.
template <int Size>
class ButterworthFilter {
 public:
  using Vector = Eigen::Matrix<double, Size, 1>;

  explicit ButterworthFilter(const ButterworthParams& params)
      : coefficients_(ButterworthCoefficients::design(params)),
        state1_(Vector::Zero()),
        state2_(Vector::Zero()),
        value_(Vector::Zero()),
        derivative_(Vector::Zero()) {}

  // Steady state at `value`: output value, zero derivative. Until the first reset
  // the filter starts from zero (initialized() false).
  void reset(const Vector& value) {
    // In steady state every delayed state equals w = x / den(1).
    const double dc = 1.0 + coefficients_.a1 + coefficients_.a2;
    state1_ = value / dc;
    state2_ = state1_;
    value_ = value;
    derivative_.setZero();
    initialized_ = true;
  }
  bool initialized() const { return initialized_; }

  // One sample; returns the filtered value.
  const Vector& update(const Vector& sample) {
    const ButterworthCoefficients& c = coefficients_;
    // Direct form II: w[k] = x[k] - a1 w[k-1] - a2 w[k-2].
    const Vector state0 = sample - c.a1 * state1_ - c.a2 * state2_;
    value_ = c.b0 * state0 + c.b1 * state1_ + c.b2 * state2_;
    derivative_ = c.derivative_gain * (state0 - state2_);
    state2_ = state1_;
    state1_ = state0;
    return value_;
  }

  const Vector& value() const { return value_; }
  const Vector& derivative() const { return derivative_; }  // units of the signal per second
  const ButterworthCoefficients& coefficients() const { return coefficients_; }

 private:
  ButterworthCoefficients coefficients_;
  Vector state1_, state2_;  // w[k-1], w[k-2]
  Vector value_, derivative_;
  bool initialized_ = false;
};

}  // namespace autotrans::indi
