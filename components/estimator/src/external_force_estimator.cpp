#include "autotrans/estimator/external_force_estimator.hpp"

namespace autotrans::estimator {

optim::LbfgsParams ExternalForceEstimatorParams::default_solver() {
  optim::LbfgsParams solver;
  solver.gradient_tolerance = 1e-7;
  solver.max_iterations = 200;
  return solver;
}

void ExternalForceEstimatorParams::validate() const {
  window.validate();
  propeller.validate();
  filter.validate();
  solver.validate();
}

namespace {

const ExternalForceEstimatorParams& validated(const ExternalForceEstimatorParams& params) {
  params.validate();
  return params;
}

}  // namespace

ExternalForceEstimator::ExternalForceEstimator(const ExternalForceEstimatorParams& params)
    : params_(validated(params)),
      propeller_(params.propeller),
      window_(params.window),
      solver_(window_.dimension(), params.solver),
      quad_acceleration_filter_(params.filter),
      payload_acceleration_filter_(params.filter),
      cable_filter_(params.filter),
      thrust_filter_(params.filter),
      forces_(Eigen::VectorXd::Zero(window_.dimension())) {}

void ExternalForceEstimator::reset() {
  window_.clear();
  forces_.setZero();
  estimate_ = ExternalForces{};
  quad_acceleration_filter_ = indi::ButterworthFilter<3>(params_.filter);
  payload_acceleration_filter_ = indi::ButterworthFilter<3>(params_.filter);
  cable_filter_ = indi::ButterworthFilter<3>(params_.filter);
  thrust_filter_ = indi::ButterworthFilter<3>(params_.filter);
}

const ExternalForces& ExternalForceEstimator::update(const ForceSample& sample) {
  // t = f R e_z, f = k_f sum n_i^2
  const Eigen::Vector3d thrust = propeller_.collective_thrust(sample.rotor_speeds) * (sample.attitude * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d rho = sample.cable_direction.normalized();
  if (!thrust_filter_.initialized()) {
    quad_acceleration_filter_.reset(sample.quad_acceleration);
    payload_acceleration_filter_.reset(sample.payload_acceleration);
    cable_filter_.reset(rho);
    thrust_filter_.reset(thrust);
  }
  WindowSample filtered;
  filtered.quad_acceleration = quad_acceleration_filter_.update(sample.quad_acceleration);
  filtered.payload_acceleration = payload_acceleration_filter_.update(sample.payload_acceleration);
  filtered.cable_direction = cable_filter_.update(rho).normalized();
  filtered.thrust = thrust_filter_.update(thrust);
  return update_filtered(filtered);
}

const ExternalForces& ExternalForceEstimator::update_filtered(const WindowSample& sample) {
  const bool first = window_.count() == 0;
  const int slot = window_.push(sample);
  // warm start: the new slot at the last estimate (or its own exact solution)
  if (first) {
    forces_.segment<6>(6 * slot) = window_.exact_forces(slot);
  } else {
    forces_.segment<3>(6 * slot) = estimate_.quad;
    forces_.segment<3>(6 * slot + 3) = estimate_.payload;
  }
  last_result_ = solver_.minimize(
      [this](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) { return window_.cost(x, gradient); }, forces_);
  const Eigen::Matrix<double, 6, 1> mean = window_.mean(forces_);
  estimate_.quad = mean.head<3>();
  estimate_.payload = mean.tail<3>();
  return estimate_;
}

}  // namespace autotrans::estimator
