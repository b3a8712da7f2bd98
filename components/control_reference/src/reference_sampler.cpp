#include "autotrans/control_reference/reference_sampler.hpp"

#include <cmath>

namespace autotrans::control_reference {

using nmpc::index::kAttitude;
using nmpc::index::kBodyRates;
using nmpc::index::kCableDirection;
using nmpc::index::kCableRate;
using nmpc::index::kPayloadPosition;
using nmpc::index::kPayloadVelocity;
using nmpc::index::kQuadPosition;
using nmpc::index::kQuadVelocity;
using nmpc::index::kThrust;

planner::SystemParams system_params_of(const nmpc::ModelParams& model) {
  planner::SystemParams params;
  params.quadrotor_mass = model.quad_mass;
  params.payload_mass = model.payload_mass;
  params.cable_length = model.cable_length;
  params.gravity = model.gravity;
  return params;
}

nmpc::ReferencePoint reference_point(const planner::FlatnessMap& map, const planner::PayloadDerivatives& d) {
  const planner::FlatState flat = map.forward(d);
  nmpc::ReferencePoint point;
  point.state.segment<3>(kQuadPosition) = flat.quadrotor_position;
  point.state.segment<3>(kPayloadPosition) = d.position;
  point.state.segment<3>(kQuadVelocity) = flat.quadrotor_velocity;
  point.state.segment<3>(kPayloadVelocity) = d.velocity;
  point.state.segment<3>(kCableDirection) = flat.cable_direction;
  point.state.segment<3>(kCableRate) = flat.cable_direction_rate;
  const Eigen::Quaterniond& q = flat.attitude;
  point.state.segment<4>(kAttitude) = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  point.input(kThrust) = flat.collective_thrust;
  point.input.segment<3>(kBodyRates) = flat.body_rates;
  return point;
}

ReferenceSampler::ReferenceSampler(const nmpc::ModelParams& model) : map_(system_params_of(model)) {}

nmpc::ReferencePoint ReferenceSampler::at(const planner::PayloadTrajectory& trajectory, double yaw, double t) const {
  planner::PayloadDerivatives d;
  d.position = trajectory.derivative(t, 0);
  d.velocity = trajectory.derivative(t, 1);
  d.acceleration = trajectory.derivative(t, 2);
  d.jerk = trajectory.derivative(t, 3);
  d.snap = trajectory.derivative(t, 4);
  d.crackle = trajectory.derivative(t, 5);
  d.yaw = yaw;
  return reference_point(map_, d);
}

void ReferenceSampler::sample(const planner::PayloadTrajectory& trajectory, double yaw, double t, double step,
                              std::vector<nmpc::ReferencePoint>& out) const {
  for (size_t k = 0; k < out.size(); ++k) out[k] = at(trajectory, yaw, t + static_cast<double>(k) * step);
}

void ReferenceSampler::hover(const Eigen::Vector3d& payload_position, double yaw,
                             std::vector<nmpc::ReferencePoint>& out) const {
  planner::PayloadDerivatives d;
  d.position = payload_position;
  d.yaw = yaw;
  const nmpc::ReferencePoint point = reference_point(map_, d);
  for (auto& node : out) node = point;
}

double zxy_yaw(const Eigen::Quaterniond& attitude) {
  // R = Rz(psi) Rx(phi) Ry(theta): its second column is Rz(psi) (-sin phi ... ) with
  // R(0,1) = -sin psi cos phi, R(1,1) = cos psi cos phi.
  const Eigen::Matrix3d r = attitude.normalized().toRotationMatrix();
  return std::atan2(-r(0, 1), r(1, 1));
}

}  // namespace autotrans::control_reference
