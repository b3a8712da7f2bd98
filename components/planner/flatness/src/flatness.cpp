#include "autotrans/planner/flatness.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "attitude.hpp"
#include "cable_kinematics.hpp"

namespace autotrans::planner {

namespace {

void require_positive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("SystemParams.") + field +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

// w = a_L + g e_z, the payload's specific force (N/kg).
Eigen::Vector3d specific_force(const Eigen::Vector3d& payload_acceleration, double gravity) {
  return payload_acceleration + Eigen::Vector3d(0.0, 0.0, gravity);
}

}  // namespace

void SystemParams::validate() const {
  require_positive(quadrotor_mass, "quadrotor_mass");
  require_positive(payload_mass, "payload_mass");
  require_positive(cable_length, "cable_length");
  require_positive(gravity, "gravity");
}

FlatnessMap::FlatnessMap(const SystemParams& params) : params_(params) { params_.validate(); }

FlatState FlatnessMap::forward(const PayloadDerivatives& d) const {
  const double mass_q = params_.quadrotor_mass;
  const double mass_total = params_.quadrotor_mass + params_.payload_mass;
  const double length = params_.cable_length;
  // u = w / |w| = -rho and its derivatives (w' = jerk, w'' = snap, w''' = crackle).
  const detail::NormalizedDerivatives k =
      detail::normalized_derivatives(specific_force(d.acceleration, params_.gravity), d.jerk, d.snap);

  FlatState state;
  state.cable_direction = -k.unit;                    // eq. (5), plain norm
  state.cable_direction_rate = -k.unit_dot;
  state.cable_direction_acceleration = -k.unit_ddot;
  state.quadrotor_position = d.position + length * k.unit;  // x_Q = x_L - l rho, eq. (3)
  state.quadrotor_velocity = d.velocity + length * k.unit_dot;
  state.quadrotor_acceleration = d.acceleration + length * k.unit_ddot;
  // F = (m_Q + m_L) w - m_Q l rho_ddot, eq. (14).
  state.thrust_vector = mass_total * k.w + mass_q * length * k.unit_ddot;
  state.collective_thrust = state.thrust_vector.norm();
  state.cable_tension = params_.payload_mass * k.norm;  // T = m_L |w|

  // dF/dt = (m_Q + m_L) j_L - m_Q l rho_dddot.
  const Eigen::Vector3d thrust_rate =
      mass_total * d.jerk + mass_q * length * detail::normalized_third_derivative(k, d.crackle);
  detail::attitude_from_thrust(state.thrust_vector, thrust_rate, d.yaw, d.yaw_rate, state.attitude,
                               state.body_rates);
  return state;
}

Eigen::Vector3d FlatnessMap::cable_direction(const Eigen::Vector3d& payload_acceleration) const {
  return -specific_force(payload_acceleration, params_.gravity).normalized();
}

Eigen::Vector3d FlatnessMap::thrust_vector(const Eigen::Vector3d& payload_acceleration,
                                           const Eigen::Vector3d& payload_jerk,
                                           const Eigen::Vector3d& payload_snap) const {
  const detail::NormalizedDerivatives k = detail::normalized_derivatives(
      specific_force(payload_acceleration, params_.gravity), payload_jerk, payload_snap);
  return (params_.quadrotor_mass + params_.payload_mass) * k.w +
         params_.quadrotor_mass * params_.cable_length * k.unit_ddot;
}

void FlatnessMap::backward(const PayloadDerivatives& d, const FlatStateGradient& upstream,
                           PayloadGradient& result) const {
  const double mass_q = params_.quadrotor_mass;
  const double mass_total = params_.quadrotor_mass + params_.payload_mass;
  const double length = params_.cable_length;
  const detail::NormalizedDerivatives k =
      detail::normalized_derivatives(specific_force(d.acceleration, params_.gravity), d.jerk, d.snap);

  // Adjoints of u, u', u'', |w| collected from every output that uses them
  // (rho = -u, x_Q = x_L + l u, v_Q = v_L + l u', a_Q = a_L + l u'',
  //  F = (m_Q + m_L) w + m_Q l u'', T = m_L |w|).
  const Eigen::Vector3d grad_unit = -upstream.cable_direction + length * upstream.quadrotor_position;
  const Eigen::Vector3d grad_unit_dot =
      -upstream.cable_direction_rate + length * upstream.quadrotor_velocity;
  const Eigen::Vector3d grad_unit_ddot = -upstream.cable_direction_acceleration +
                                         length * upstream.quadrotor_acceleration +
                                         mass_q * length * upstream.thrust_vector;
  const double grad_norm = params_.payload_mass * upstream.cable_tension;

  // Direct dependencies on x_L, v_L, a_L (dw/da_L = I).
  result.position += upstream.quadrotor_position;
  result.velocity += upstream.quadrotor_velocity;
  result.acceleration += upstream.quadrotor_acceleration + mass_total * upstream.thrust_vector;
  detail::normalized_derivatives_backward(k, grad_unit, grad_unit_dot, grad_unit_ddot, grad_norm,
                                          result.acceleration, result.jerk, result.snap);
}

Eigen::Vector3d FlatnessMap::cable_point(const Eigen::Vector3d& payload_position,
                                         const Eigen::Vector3d& payload_acceleration,
                                         double s) const {
  // p(s) = x_L - s l rho = x_L + s l u.
  return payload_position +
         s * params_.cable_length * specific_force(payload_acceleration, params_.gravity).normalized();
}

Eigen::Matrix3d FlatnessMap::cable_point_jacobian(const Eigen::Vector3d& payload_acceleration,
                                                  double s) const {
  const Eigen::Vector3d w = specific_force(payload_acceleration, params_.gravity);
  const double norm = w.norm();
  const Eigen::Vector3d unit = w / norm;
  // d u / d w = (I - u u^T) / |w|.
  return (s * params_.cable_length / norm) *
         (Eigen::Matrix3d::Identity() - unit * unit.transpose());
}

}  // namespace autotrans::planner
