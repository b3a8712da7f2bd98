#include "autotrans/indi/butterworth.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::indi {

void ButterworthParams::validate() const {
  if (!(sample_rate_hz > 0) || !std::isfinite(sample_rate_hz))
    throw std::invalid_argument("sample_rate_hz must be positive and finite (got " + std::to_string(sample_rate_hz) + ")");
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * sample_rate_hz))
    throw std::invalid_argument("cutoff_hz must be in (0, sample_rate_hz / 2) (got " + std::to_string(cutoff_hz) + ")");
}

ButterworthCoefficients ButterworthCoefficients::design(const ButterworthParams& params) {
  params.validate();
  const double period = 1.0 / params.sample_rate_hz;
  const double cutoff = 2.0 * M_PI * params.cutoff_hz;         // w_c, rad/s
  const double k = cutoff / std::tan(0.5 * cutoff * period);  // prewarped bilinear constant K
  // den(s) (1 + z^-1)^2 with s = K (1 - z^-1)/(1 + z^-1):
  //   (K^2 + sqrt2 w_c K + w_c^2) + 2 (w_c^2 - K^2) z^-1 + (K^2 - sqrt2 w_c K + w_c^2) z^-2
  const double a0 = k * k + M_SQRT2 * cutoff * k + cutoff * cutoff;
  ButterworthCoefficients c;
  c.a1 = 2.0 * (cutoff * cutoff - k * k) / a0;
  c.a2 = (k * k - M_SQRT2 * cutoff * k + cutoff * cutoff) / a0;
  // w_c^2 (1 + z^-1)^2 / den
  c.b0 = cutoff * cutoff / a0;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  // (2/T) (1 - z^-1)/(1 + z^-1) H_d = w_c^2 (2/T) (1 - z^-2) / den
  c.derivative_gain = cutoff * cutoff * (2.0 / period) / a0;
  c.sample_rate_hz = params.sample_rate_hz;
  return c;
}

namespace {

// a0 + a1 z^-1 + a2 z^-2 at z = e^{j 2 pi f T}.
std::complex<double> polynomial(double c0, double c1, double c2, double frequency_hz, double sample_rate_hz) {
  const std::complex<double> z_inverse = std::polar(1.0, -2.0 * M_PI * frequency_hz / sample_rate_hz);
  return c0 + z_inverse * (c1 + z_inverse * c2);
}

}  // namespace

std::complex<double> ButterworthCoefficients::response(double frequency_hz) const {
  return polynomial(b0, b1, b2, frequency_hz, sample_rate_hz) / polynomial(1.0, a1, a2, frequency_hz, sample_rate_hz);
}

std::complex<double> ButterworthCoefficients::derivative_response(double frequency_hz) const {
  return polynomial(derivative_gain, 0.0, -derivative_gain, frequency_hz, sample_rate_hz) /
         polynomial(1.0, a1, a2, frequency_hz, sample_rate_hz);
}

double ButterworthCoefficients::low_frequency_delay() const {
  // For N(z)/D(z) with N(1) = D(1): delay in samples = sum k n_k / N(1) - sum k a_k / D(1).
  const double numerator = b0 + b1 + b2, denominator = 1.0 + a1 + a2;
  const double samples = (b1 + 2.0 * b2) / numerator - (a1 + 2.0 * a2) / denominator;
  return samples / sample_rate_hz;
}

}  // namespace autotrans::indi
