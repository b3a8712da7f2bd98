// Rigid-body physics of a quadrotor carrying a point-mass payload on a massless
// cable, integrated with classical RK4.
//
// World frame ENU (z up), body frame FLU, SI units. The cable joins the payload to a
// mount point r (body frame) that may be offset from the quadrotor's centre of mass.
// It is a unilateral constraint |x_L - p_m| <= l, p_m = x_Q + R r:
//
//  * taut: a rigid massless rod. The tension T follows from differentiating the
//    constraint twice (docs/simulator.md, "Cable tension"):
//        T (1/m_L + 1/m_Q + u^T J^-1 u) = |d_dot|^2/|d| + rho.F_L/m_L - rho.F_Q/m_Q
//                                         - (J^-1 tau_0).u - rho_b.(w x (w x r)),
//    d = x_L - p_m, rho = d/|d|, rho_b = R^T rho, u = r x rho_b, F_Q and F_L all
//    non-cable forces, tau_0 = tau_rotors - w x J w. The payload feels -T rho, the
//    quadrotor +T rho at the mount, and the torque T u.
//    After every step, positions and velocities are projected back onto the
//    constraint (mass-weighted along rho), so |d| = l to rounding.
//  * slack: when T would be negative the cable goes slack; both bodies move freely
//    until |d| reaches l while separating, when an inelastic impulse along rho
//    removes their separating velocity (re-tightening jerk).
//
// Rotors: first-order speed dynamics n_dot = (n_cmd - n) / tau_m with n_cmd clamped
// to the speed limits (0 when disarmed), thrust and torque from RotorModel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autotrans/sim/rotor_model.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::sim {

struct PhysicsState {
  Eigen::Vector3d quad_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d quad_velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quad_attitude = Eigen::Quaterniond::Identity();  // body to world
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();               // rad/s, body
  Eigen::Vector3d payload_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d payload_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector4d rotor_speeds = Eigen::Vector4d::Zero();             // rad/s
  bool cable_taut = true;
};

// Forces the environment applies, besides gravity, thrust and the cable.
struct Aerodynamics {
  double air_density = 1.225;                               // kg/m^3
  double quad_drag_area = 0;                                // C_d A of the quadrotor, m^2
  double payload_drag_area = 0;                             // C_d A of the payload, m^2
  Eigen::Vector3d rotor_drag = Eigen::Vector3d::Zero();     // linear rotor drag, body frame, N/(m/s)
};

// What happened in the last step, for logs and tests.
struct StepInfo {
  double tension = 0;           // N, at the start of the step (0 when slack)
  bool retightened = false;     // an inelastic jerk happened at the end of the step
  double impulse = 0;           // N s of that jerk
};

class Physics {
 public:
  Physics(const vehicle::Vehicle& vehicle, const Aerodynamics& aerodynamics);

  // Hanging at rest: payload at payload_position, quadrotor l above the mount.
  void reset_hanging(const Eigen::Vector3d& payload_position, double yaw, const Eigen::Vector4d& rotor_speeds);
  void set_state(const PhysicsState& state);
  const PhysicsState& state() const { return state_; }

  // Advances by dt with the given rotor speed commands (rad/s) and wind velocity (world).
  StepInfo step(double dt, const Eigen::Vector4d& rotor_command, const Eigen::Vector3d& wind);

  void set_armed(bool armed) { armed_ = armed; }
  // Payload mass may change in flight (a weight hooked on); the cable must be taut or slack as it is.
  void set_payload_mass(double mass) { vehicle_.payload_mass = mass; }
  void set_external_forces(const Eigen::Vector3d& on_quad, const Eigen::Vector3d& on_payload) {
    external_quad_ = on_quad;
    external_payload_ = on_payload;
  }

  const vehicle::Vehicle& vehicle() const { return vehicle_; }
  const RotorModel& rotors() const { return rotors_; }

  // Derived quantities of the current state.
  Eigen::Vector3d mount_position() const;
  double cable_distance() const;  // |x_L - p_m|
  double tension() const;         // that the cable would carry now (may be negative: about to go slack)
  // Total mechanical energy (kinetic incl. rotation, potential), J; rotors' spin excluded.
  double energy() const;
  // Accelerations of the last derivative evaluation at the start of a step (world, m/s^2).
  const Eigen::Vector3d& quad_acceleration() const { return quad_acceleration_; }
  const Eigen::Vector3d& payload_acceleration() const { return payload_acceleration_; }

  // Rotor speeds holding the hanging system still, cable torque of an offset mount included.
  Eigen::Vector4d hover_rotor_speeds() const;

 private:
  struct Derivative {
    Eigen::Vector3d quad_velocity, quad_acceleration;
    Eigen::Vector4d attitude_rate;  // quaternion coefficients (w, x, y, z)
    Eigen::Vector3d angular_acceleration;
    Eigen::Vector3d payload_velocity, payload_acceleration;
    Eigen::Vector4d rotor_acceleration;
    double tension;
  };
  Derivative derivative(const PhysicsState& s, const Eigen::Vector4d& command, const Eigen::Vector3d& wind,
                        bool taut) const;
  double effective_inverse_mass(const PhysicsState& s, const Eigen::Vector3d& rho) const;
  // Removes the velocity along the cable (impulse) and puts |d| back to l.
  double project_onto_cable(PhysicsState& s, bool remove_separation_only) const;
  Eigen::Vector4d clamp_command(const Eigen::Vector4d& command) const;

  vehicle::Vehicle vehicle_;
  Aerodynamics aero_;
  RotorModel rotors_;
  Eigen::Matrix3d inertia_inverse_;
  PhysicsState state_;
  bool armed_ = true;
  Eigen::Vector3d external_quad_ = Eigen::Vector3d::Zero(), external_payload_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d quad_acceleration_ = Eigen::Vector3d::Zero(), payload_acceleration_ = Eigen::Vector3d::Zero();
};

}  // namespace autotrans::sim
