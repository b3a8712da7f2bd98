#pragma once
// Differential flatness of a quadrotor carrying a point-mass payload on a taut,
// massless cable of fixed length (AutoTrans, Li et al. RA-L 2023, section II-B).
//
// Flat output: the payload position x_L(t) and the quadrotor yaw psi(t).
// Frames and units: world ENU (z up, gravity along -e_z), body FLU, Hamilton
// quaternions, SI units (m, s, kg, N, rad).
//
// With w = a_L + g e_z (the payload's specific force, N/kg) the taut cable implies
//   rho   = -w / |w|                        cable direction, quadrotor -> payload
//                                           (paper eq. (5) with the plain norm)
//   T     = m_L |w|                         cable tension, so m_L a_L = -m_L g e_z - T rho
//   x_Q   = x_L - l rho                     paper eq. (3)
//   v_Q   = v_L - l rho_dot,  a_Q = a_L - l rho_ddot
//   F     = f R e_z = m_Q (a_Q + g e_z) + m_L w
//         = (m_Q + m_L) w - m_Q l rho_ddot  paper eq. (14)
// rho_dot needs the payload jerk, rho_ddot the snap, and dF/dt (hence the body
// rates) the crackle (5th derivative). A degree-7 MINCO spline has a continuous
// crackle; when it is unknown leave PayloadDerivatives::crackle at zero, which
// only affects FlatState::body_rates.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace autotrans::planner {

// Physical parameters of the vehicle. Defaults: the default vehicle of
// specs/scenario-v1.md.
struct SystemParams {
  double quadrotor_mass = 1.150;  // kg, m_Q
  double payload_mass = 0.283;    // kg, m_L
  double cable_length = 0.668;    // m, l
  double gravity = 9.81;          // m/s^2, g (acts along -z)
  // Throws std::invalid_argument naming the field unless every value is finite and > 0.
  void validate() const;
};

// Payload flat-output derivatives at one instant, world frame ENU.
struct PayloadDerivatives {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          // m/s^3
  Eigen::Vector3d snap = Eigen::Vector3d::Zero();          // m/s^4
  Eigen::Vector3d crackle = Eigen::Vector3d::Zero();       // m/s^5, only used for body_rates
  double yaw = 0.0;       // rad, quadrotor heading (see FlatnessMap::forward)
  double yaw_rate = 0.0;  // rad/s
};

// Everything the taut cable implies at one instant (world frame unless noted).
struct FlatState {
  Eigen::Vector3d cable_direction = Eigen::Vector3d::Zero();               // rho, unit
  Eigen::Vector3d cable_direction_rate = Eigen::Vector3d::Zero();          // rho_dot, 1/s
  Eigen::Vector3d cable_direction_acceleration = Eigen::Vector3d::Zero();  // rho_ddot, 1/s^2
  Eigen::Vector3d quadrotor_position = Eigen::Vector3d::Zero();            // m
  Eigen::Vector3d quadrotor_velocity = Eigen::Vector3d::Zero();            // m/s
  Eigen::Vector3d quadrotor_acceleration = Eigen::Vector3d::Zero();        // m/s^2
  Eigen::Vector3d thrust_vector = Eigen::Vector3d::Zero();                 // N, f R e_z
  double collective_thrust = 0.0;                                          // N, |thrust_vector|
  double cable_tension = 0.0;                                              // N, T = m_L |a_L + g e_z|
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();            // body (FLU) -> world
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();                    // rad/s, body frame
};

// Upstream gradient dL/d(field) of a scalar L with respect to the differentiable
// fields of FlatState. Fields left at zero contribute nothing. (collective_thrust
// is |thrust_vector|; put its chain rule into thrust_vector.)
struct FlatStateGradient {
  Eigen::Vector3d cable_direction = Eigen::Vector3d::Zero();
  Eigen::Vector3d cable_direction_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d cable_direction_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d quadrotor_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d quadrotor_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d quadrotor_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d thrust_vector = Eigen::Vector3d::Zero();
  double cable_tension = 0.0;
};

// dL/d(payload position, velocity, acceleration, jerk, snap).
struct PayloadGradient {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();
  Eigen::Vector3d snap = Eigen::Vector3d::Zero();
};

// The flatness map and its reverse-mode derivative. All member functions are
// allocation-free (fixed-size Eigen) and const, so one map can be shared by threads.
// Preconditions: |a_L + g e_z| > 0 (the cable is not in free fall); callers keep
// the cable taut with the penalty of penalties.hpp.
class FlatnessMap {
 public:
  // Calls params.validate().
  explicit FlatnessMap(const SystemParams& params);

  const SystemParams& params() const { return params_; }

  // The full state. Attitude construction (documented choice): body z axis
  // z_B = F/|F| (e_z when |F| < 1e-9 N); heading reference x_C = (cos psi, sin psi, 0);
  // y_B = z_B x x_C / |z_B x x_C|, x_B = y_B x z_B (Mellinger & Kumar 2011), so psi
  // is the yaw of the Z-X-Y Euler decomposition R = Rz(psi) Rx(roll) Ry(pitch)
  // (not the Z-Y-X yaw; both agree at zero tilt). When |z_B x x_C| < 1e-6 (thrust axis
  // within 1e-6 rad of x_C, i.e. tilted 90 degrees) the construction switches to
  // y_C = (-sin psi, cos psi, 0): x_B = y_C x z_B normalised, y_B = z_B x x_B.
  // Body rates follow from z_B_dot = (I - z_B z_B^T) F_dot / |F| (F_dot needs the
  // crackle) and from differentiating the heading condition x_C . y_B = 0 (exact,
  // not the small-tilt approximation omega_z = psi_dot z_B.z).
  FlatState forward(const PayloadDerivatives& d) const;

  // rho(a_L) alone.
  Eigen::Vector3d cable_direction(const Eigen::Vector3d& payload_acceleration) const;

  // F = f R e_z (N) from a_L, j_L, s_L alone; cheaper than forward().
  Eigen::Vector3d thrust_vector(const Eigen::Vector3d& payload_acceleration,
                                const Eigen::Vector3d& payload_jerk,
                                const Eigen::Vector3d& payload_snap) const;

  // Reverse mode: ADDS dL/d(payload derivatives) to `result` given the upstream
  // gradient dL/d(FlatState fields) at the state forward(d) describes. Does not
  // read d.crackle, d.yaw, d.yaw_rate (attitude and body rates carry no gradient).
  void backward(const PayloadDerivatives& d, const FlatStateGradient& upstream,
                PayloadGradient& result) const;

  // Point on the cable at fraction s in [0, 1] from the payload (s = 0) to the
  // quadrotor (s = 1): p(s) = x_L - s l rho(a_L) (paper eq. (16), l_s = s l).
  Eigen::Vector3d cable_point(const Eigen::Vector3d& payload_position,
                              const Eigen::Vector3d& payload_acceleration, double s) const;
  // d p(s) / d a_L = s l (I - u u^T) / |w| with u = w / |w|, w = a_L + g e_z.
  // (d p(s) / d x_L is the identity.)
  Eigen::Matrix3d cable_point_jacobian(const Eigen::Vector3d& payload_acceleration,
                                       double s) const;

 private:
  SystemParams params_;
};

}  // namespace autotrans::planner
