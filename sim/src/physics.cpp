#include "autotrans/sim/physics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace autotrans::sim {

namespace {

const Eigen::Vector3d kUp(0, 0, 1);

// Quadratic drag of a body moving at v through air moving at wind.
Eigen::Vector3d air_drag(double density, double drag_area, const Eigen::Vector3d& v, const Eigen::Vector3d& wind) {
  const Eigen::Vector3d relative = v - wind;
  return -0.5 * density * drag_area * relative.norm() * relative;
}

}  // namespace

Physics::Physics(const vehicle::Vehicle& vehicle, const Aerodynamics& aerodynamics)
    : vehicle_(vehicle), aero_(aerodynamics), rotors_(vehicle.rotor), inertia_inverse_(vehicle.inertia.inverse()) {}

void Physics::set_state(const PhysicsState& state) {
  state_ = state;
  state_.quad_attitude.normalize();
}

Eigen::Vector3d Physics::mount_position() const {
  return state_.quad_position + state_.quad_attitude * vehicle_.cable_mount;
}

double Physics::cable_distance() const { return (state_.payload_position - mount_position()).norm(); }

void Physics::reset_hanging(const Eigen::Vector3d& payload_position, double yaw, const Eigen::Vector4d& rotor_speeds) {
  PhysicsState s;
  s.quad_attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, kUp));
  s.payload_position = payload_position;
  s.quad_position = payload_position + vehicle_.cable_length * kUp - s.quad_attitude * vehicle_.cable_mount;
  s.rotor_speeds = rotor_speeds;
  s.cable_taut = true;
  state_ = s;
}

Eigen::Vector4d Physics::clamp_command(const Eigen::Vector4d& command) const {
  if (!armed_) return Eigen::Vector4d::Zero();
  return command.cwiseMax(vehicle_.rotor.min_speed).cwiseMin(vehicle_.rotor.max_speed);
}

double Physics::effective_inverse_mass(const PhysicsState& s, const Eigen::Vector3d& rho) const {
  const Eigen::Vector3d rho_body = s.quad_attitude.conjugate() * rho;
  const Eigen::Vector3d u = vehicle_.cable_mount.cross(rho_body);
  return 1.0 / vehicle_.payload_mass + 1.0 / vehicle_.quad_mass + u.dot(inertia_inverse_ * u);
}

Physics::Derivative Physics::derivative(const PhysicsState& s, const Eigen::Vector4d& command,
                                        const Eigen::Vector3d& wind, bool taut) const {
  const Eigen::Matrix3d rotation = s.quad_attitude.toRotationMatrix();
  const Eigen::Vector3d& w = s.body_rates;
  const double m_q = vehicle_.quad_mass, m_l = vehicle_.payload_mass, g = vehicle_.gravity;

  Derivative d;
  d.rotor_acceleration = (command - s.rotor_speeds) / vehicle_.rotor.time_constant;
  const Eigen::Vector4d wrench = rotors_.wrench(s.rotor_speeds, d.rotor_acceleration);

  // Non-cable forces (world) and torque (body). Rotor drag (blade flapping and
  // induced drag) is linear in the rotor discs' velocity through the air, body frame.
  const Eigen::Vector3d body_airspeed = rotation.transpose() * (s.quad_velocity - wind);
  const Eigen::Vector3d force_quad = wrench(0) * rotation.col(2) - m_q * g * kUp +
                                     air_drag(aero_.air_density, aero_.quad_drag_area, s.quad_velocity, wind) -
                                     rotation * aero_.rotor_drag.cwiseProduct(body_airspeed) + external_quad_;
  const Eigen::Vector3d force_payload = -m_l * g * kUp +
                                        air_drag(aero_.air_density, aero_.payload_drag_area, s.payload_velocity, wind) +
                                        external_payload_;
  // Euler's equation of the body with its spinning rotors, whose angular momentum
  // h = J_p sum_i s_i n_i e_z (s_i = +1 counter-clockwise) turns with the body:
  //     J w_dot = tau_rotors - w x (J w + h)
  // (the rotors' own acceleration, -J_p sum_i s_i n_dot_i e_z, is in G2 of the wrench).
  const Eigen::Vector3d rotor_momentum(0, 0, vehicle_.rotor.rotor_inertia * rotors_.spin().dot(s.rotor_speeds));
  const Eigen::Vector3d torque_free = wrench.tail<3>() - w.cross(vehicle_.inertia * w + rotor_momentum);

  double tension = 0;
  Eigen::Vector3d rho = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero();
  if (taut) {
    const Eigen::Vector3d& r = vehicle_.cable_mount;
    const Eigen::Vector3d mount_velocity = s.quad_velocity + rotation * w.cross(r);
    const Eigen::Vector3d d_vec = s.payload_position - (s.quad_position + rotation * r);
    const Eigen::Vector3d d_dot = s.payload_velocity - mount_velocity;
    const double distance = d_vec.norm();
    rho = d_vec / distance;
    const Eigen::Vector3d rho_body = rotation.transpose() * rho;
    u = r.cross(rho_body);
    const double numerator = d_dot.squaredNorm() / distance + rho.dot(force_payload) / m_l -
                             rho.dot(force_quad) / m_q - (inertia_inverse_ * torque_free).dot(u) -
                             rho_body.dot(w.cross(w.cross(r)));
    tension = numerator / (1.0 / m_l + 1.0 / m_q + u.dot(inertia_inverse_ * u));
  }
  d.tension = tension;
  d.quad_velocity = s.quad_velocity;
  d.quad_acceleration = (force_quad + tension * rho) / m_q;
  d.payload_velocity = s.payload_velocity;
  d.payload_acceleration = (force_payload - tension * rho) / m_l;
  d.angular_acceleration = inertia_inverse_ * (torque_free + tension * u);
  // q_dot = 1/2 q (x) (0, w)
  const Eigen::Quaterniond q_dot = s.quad_attitude * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
  d.attitude_rate << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();
  return d;
}

double Physics::tension() const {
  return derivative(state_, clamp_command(state_.rotor_speeds), Eigen::Vector3d::Zero(), true).tension;
}

double Physics::project_onto_cable(PhysicsState& s, bool remove_separation_only) const {
  const double m_q = vehicle_.quad_mass, m_l = vehicle_.payload_mass;
  const Eigen::Vector3d r = vehicle_.cable_mount;
  // Position: move both bodies along the cable, inversely to their masses.
  Eigen::Vector3d d_vec = s.payload_position - (s.quad_position + s.quad_attitude * r);
  double distance = d_vec.norm();
  Eigen::Vector3d rho = d_vec / distance;
  const double excess = distance - vehicle_.cable_length;
  s.payload_position -= rho * excess * m_q / (m_q + m_l);
  s.quad_position += rho * excess * m_l / (m_q + m_l);
  d_vec = s.payload_position - (s.quad_position + s.quad_attitude * r);
  rho = d_vec.normalized();
  // Velocity: an impulse j along the cable cancels the relative speed along it.
  const Eigen::Vector3d mount_velocity = s.quad_velocity + s.quad_attitude * s.body_rates.cross(r);
  const double separating = rho.dot(s.payload_velocity - mount_velocity);
  if (remove_separation_only && separating <= 0) return 0;
  const double impulse = separating / effective_inverse_mass(s, rho);
  const Eigen::Vector3d u = r.cross(s.quad_attitude.conjugate() * rho);
  s.payload_velocity -= impulse * rho / m_l;
  s.quad_velocity += impulse * rho / m_q;
  s.body_rates += inertia_inverse_ * (impulse * u);
  return impulse;
}

StepInfo Physics::step(double dt, const Eigen::Vector4d& rotor_command, const Eigen::Vector3d& wind) {
  StepInfo info;
  const Eigen::Vector4d command = clamp_command(rotor_command);
  bool taut = state_.cable_taut;
  if (taut) {
    // A cable cannot push: slack when the bodies approach along it or when holding
    // them at distance l would take a negative tension.
    const Eigen::Vector3d d_vec = state_.payload_position - mount_position();
    const Eigen::Vector3d mount_velocity =
        state_.quad_velocity + state_.quad_attitude * state_.body_rates.cross(vehicle_.cable_mount);
    const double separating = d_vec.normalized().dot(state_.payload_velocity - mount_velocity);
    if (separating < -1e-9 || derivative(state_, command, wind, true).tension < 0) taut = false;
  }
  auto advance = [&](const PhysicsState& base, const Derivative& k, double h) {
    PhysicsState s = base;
    s.quad_position += h * k.quad_velocity;
    s.quad_velocity += h * k.quad_acceleration;
    s.quad_attitude.coeffs() += h * Eigen::Vector4d(k.attitude_rate(1), k.attitude_rate(2), k.attitude_rate(3),
                                                    k.attitude_rate(0));  // Eigen stores (x, y, z, w)
    s.body_rates += h * k.angular_acceleration;
    s.payload_position += h * k.payload_velocity;
    s.payload_velocity += h * k.payload_acceleration;
    s.rotor_speeds += h * k.rotor_acceleration;
    return s;
  };
  const Derivative k1 = derivative(state_, command, wind, taut);
  const Derivative k2 = derivative(advance(state_, k1, 0.5 * dt), command, wind, taut);
  const Derivative k3 = derivative(advance(state_, k2, 0.5 * dt), command, wind, taut);
  const Derivative k4 = derivative(advance(state_, k3, dt), command, wind, taut);
  Derivative sum;
  sum.quad_velocity = (k1.quad_velocity + 2 * k2.quad_velocity + 2 * k3.quad_velocity + k4.quad_velocity) / 6;
  sum.quad_acceleration =
      (k1.quad_acceleration + 2 * k2.quad_acceleration + 2 * k3.quad_acceleration + k4.quad_acceleration) / 6;
  sum.attitude_rate = (k1.attitude_rate + 2 * k2.attitude_rate + 2 * k3.attitude_rate + k4.attitude_rate) / 6;
  sum.angular_acceleration = (k1.angular_acceleration + 2 * k2.angular_acceleration + 2 * k3.angular_acceleration +
                              k4.angular_acceleration) / 6;
  sum.payload_velocity =
      (k1.payload_velocity + 2 * k2.payload_velocity + 2 * k3.payload_velocity + k4.payload_velocity) / 6;
  sum.payload_acceleration = (k1.payload_acceleration + 2 * k2.payload_acceleration + 2 * k3.payload_acceleration +
                              k4.payload_acceleration) / 6;
  sum.rotor_acceleration =
      (k1.rotor_acceleration + 2 * k2.rotor_acceleration + 2 * k3.rotor_acceleration + k4.rotor_acceleration) / 6;
  quad_acceleration_ = k1.quad_acceleration;
  payload_acceleration_ = k1.payload_acceleration;
  info.tension = taut ? k1.tension : 0.0;

  PhysicsState next = advance(state_, sum, dt);
  next.quad_attitude.normalize();
  if (taut) {
    project_onto_cable(next, false);  // constraint stabilisation: exact length and no stretch rate
    next.cable_taut = true;
  } else {
    next.cable_taut = false;
    const double distance =
        (next.payload_position - (next.quad_position + next.quad_attitude * vehicle_.cable_mount)).norm();
    if (distance >= vehicle_.cable_length) {
      info.impulse = project_onto_cable(next, true);
      info.retightened = info.impulse > 0;
      next.cable_taut = true;
    }
  }
  state_ = next;
  return info;
}

double Physics::energy() const {
  const double m_q = vehicle_.quad_mass, m_l = vehicle_.payload_mass, g = vehicle_.gravity;
  return 0.5 * m_q * state_.quad_velocity.squaredNorm() + 0.5 * m_l * state_.payload_velocity.squaredNorm() +
         0.5 * state_.body_rates.dot(vehicle_.inertia * state_.body_rates) + m_q * g * state_.quad_position.z() +
         m_l * g * state_.payload_position.z();
}

Eigen::Vector4d Physics::hover_rotor_speeds() const {
  // Hanging still: tension m_L g along -z at the mount, thrust carries the weight,
  // rotors cancel the torque T u of an offset mount.
  const double weight = (vehicle_.quad_mass + vehicle_.payload_mass) * vehicle_.gravity;
  const Eigen::Vector3d rho_body = state_.quad_attitude.conjugate() * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d cable_torque = vehicle_.payload_mass * vehicle_.gravity * vehicle_.cable_mount.cross(rho_body);
  Eigen::Vector4d wrench;
  wrench << weight, -cable_torque;
  return rotors_.squared_speeds_for(wrench).cwiseMax(0).cwiseSqrt();
}

}  // namespace autotrans::sim
