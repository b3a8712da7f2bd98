#include "autotrans/indi/rate_controller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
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

namespace {

const RateLoopParams& validated(const RateLoopParams& params) {
  params.validate();
  return params;
}

}  // namespace

RateController::RateController(const RateLoopParams& params)
    : params_(validated(params)), allocator_(PropellerModel(params.propeller)) {}

RotorCommand RateController::update(const RateCommand& command, const Eigen::Vector3d& gyro) const {
  const Eigen::Matrix3d& inertia = params_.inertia;
  const Eigen::Vector3d angular_acceleration =
      params_.rate_gain.cwiseProduct(command.body_rates - gyro) + command.angular_acceleration;
  RotorCommand out;
  out.demanded_wrench << command.collective_thrust, inertia * angular_acceleration + gyro.cross(inertia * gyro);
  out.allocation = allocator_.allocate_steady(out.demanded_wrench);
  return out;
}

}  // namespace autotrans::indi
