#include "autotrans/sim/disturbances.hpp"

#include <algorithm>
#include <cmath>

namespace autotrans::sim {

Wind::Wind(const WindParams& params, uint64_t seed) : params_(params), random_(seed) {
  // Start in the stationary distribution, so statistics hold from t = 0.
  for (int axis = 0; axis < 3; ++axis) gust_(axis) = params_.gust_sigma * normal_(random_);
}

double Wind::correlation_time() const { return params_.gust_length / std::max(params_.mean.norm(), 1.0); }

Eigen::Vector3d Wind::step(double dt) {
  if (params_.gust_sigma > 0) {
    const double a = std::exp(-dt / correlation_time());
    const double scale = params_.gust_sigma * std::sqrt(1.0 - a * a);
    for (int axis = 0; axis < 3; ++axis) gust_(axis) = a * gust_(axis) + scale * normal_(random_);
  }
  return params_.mean + gust_;
}

}  // namespace autotrans::sim
