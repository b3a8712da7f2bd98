#include "autotrans/indi/rate_loop.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace autotrans::indi {

void RateLoopParams::validate() const {
  if (!inertia.allFinite() || !inertia.isApprox(inertia.transpose(), 1e-12) ||
      inertia.llt().info() != Eigen::Success)
    throw std::invalid_argument("inertia must be finite, symmetric and positive definite");
  if (!rate_gain.allFinite() || !(rate_gain.minCoeff() > 0))
    throw std::invalid_argument("rate_gain must be positive and finite on every axis");
  propeller.validate();
}

}  // namespace autotrans::indi
