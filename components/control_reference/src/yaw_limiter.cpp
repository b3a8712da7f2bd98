#include "autotrans/control_reference/yaw_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace autotrans::control_reference {

double yaw_difference(double from, double to) {
  double d = std::remainder(to - from, 2.0 * std::numbers::pi);  // in [-pi, pi]
  if (d <= -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return d;
}

namespace {
double wrapped(double yaw) { return yaw_difference(0.0, yaw); }
}  // namespace

YawLimiter::YawLimiter(double max_rate) : max_rate_(max_rate) {
  if (!(std::isfinite(max_rate) && max_rate > 0.0)) {
    throw std::invalid_argument("YawLimiter: max_rate must be finite and > 0 rad/s");
  }
}

void YawLimiter::reset(double yaw, int64_t t_ns) {
  started_ = true;
  yaw_ = wrapped(yaw);
  t_ns_ = t_ns;
}

double YawLimiter::update(double target, int64_t t_ns) {
  if (!started_) {
    reset(target, t_ns);
    return yaw_;
  }
  const double elapsed = t_ns > t_ns_ ? 1e-9 * static_cast<double>(t_ns - t_ns_) : 0.0;
  t_ns_ = std::max(t_ns, t_ns_);
  yaw_ = predict(target, elapsed);
  return yaw_;
}

double YawLimiter::predict(double target, double ahead_s) const {
  const double step = max_rate_ * std::max(ahead_s, 0.0);
  const double error = yaw_difference(yaw_, target);
  return wrapped(yaw_ + std::clamp(error, -step, step));
}

}  // namespace autotrans::control_reference
