#include "autotrans/planner/virtual_time.hpp"

#include <cmath>
#include <stdexcept>

namespace autotrans::planner {

double duration_from_virtual(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  return 2.0 / ((tau - 2.0) * tau + 2.0);
}

double virtual_from_duration(double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw std::invalid_argument("virtual_from_duration: duration must be finite and > 0");
  }
  if (duration > 1.0) return std::sqrt(2.0 * duration - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / duration - 1.0);
}

double duration_derivative(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double denominator = (tau - 2.0) * tau + 2.0;
  return 4.0 * (1.0 - tau) / (denominator * denominator);
}

}  // namespace autotrans::planner
