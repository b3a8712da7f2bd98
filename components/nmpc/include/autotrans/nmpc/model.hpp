// Prediction model of the AutoTrans NMPC (paper section V.A): a quadrotor carrying a
// point-mass payload on a taut massless cable of length l, with external forces.
//
// World frame ENU (z up, gravity -z), body frame FLU, SI units.
// State  x = [x_Q, x_L, v_Q, v_L, rho, rho_dot, q]      (3+3+3+3+3+3+4 = 22)
//   x_Q, x_L  quadrotor / payload position, m (world)
//   v_Q, v_L  their velocities, m/s (world)
//   rho       cable direction, unit vector from quadrotor to payload (world)
//   rho_dot   its rate, 1/s
//   q         attitude, Hamilton quaternion body->world, stored (w, x, y, z)
// Input  u = [f, omega]: collective thrust f (N, along body +z), body rates omega (rad/s, FLU).
// Parameters: external forces f_Q on the quadrotor and f_L on the payload (N, world),
// masses, cable length and g in ModelParams.
//
// Cable tension (derived here; the paper's eq. (20) is not used). With non-cable forces
//   F_Q = f R e_z - m_Q g e_z + f_Q,   F_L = -m_L g e_z + f_L,
//   m_Q a_Q = F_Q + T rho,            m_L a_L = F_L - T rho,
// the constraint |x_L - x_Q|^2 = l^2 with x_L - x_Q = l rho differentiated twice gives
// rho . rho_ddot = -|rho_dot|^2 and l rho_ddot = a_L - a_Q. Dotting the latter with rho:
//   T (1/m_Q + 1/m_L) = l |rho_dot|^2 + rho . D,    D = F_L/m_L - F_Q/m_Q
//                                                     = f_L/m_L - (f R e_z + f_Q)/m_Q
//   =>  T = mu (l |rho_dot|^2 + rho . D),  mu = m_Q m_L / (m_Q + m_L)          (tension)
//   =>  rho_ddot = (D - (rho . D) rho) / l - |rho_dot|^2 rho                   (cf. eq. (21))
// With these, a_L - a_Q = l rho_ddot holds identically for every state, so RK4 keeps
// x_L - x_Q - l rho constant along a prediction (it is linear in the state).
// Attitude kinematics: q_dot = 1/2 q (x) (0, omega).
#pragma once

#include <Eigen/Core>

namespace autotrans::nmpc {

inline constexpr int kStateSize = 22;
inline constexpr int kInputSize = 4;
// Tangent (error-state) dimension: the quaternion's 4 coordinates become a 3-D rotation vector.
inline constexpr int kErrorSize = 21;

using State = Eigen::Matrix<double, kStateSize, 1>;
using Input = Eigen::Matrix<double, kInputSize, 1>;
using ErrorState = Eigen::Matrix<double, kErrorSize, 1>;
using StateJacobian = Eigen::Matrix<double, kStateSize, kStateSize>;
using InputJacobian = Eigen::Matrix<double, kStateSize, kInputSize>;

// Offsets of the blocks of State (and, up to kAttitude, of ErrorState).
namespace index {
inline constexpr int kQuadPosition = 0;
inline constexpr int kPayloadPosition = 3;
inline constexpr int kQuadVelocity = 6;
inline constexpr int kPayloadVelocity = 9;
inline constexpr int kCableDirection = 12;
inline constexpr int kCableRate = 15;
inline constexpr int kAttitude = 18;  // State: q (w, x, y, z); ErrorState: rotation vector (body frame), rad
inline constexpr int kThrust = 0;     // Input
inline constexpr int kBodyRates = 1;  // Input
}  // namespace index

struct ModelParams {
  double quad_mass = 1.150;     // m_Q, kg (scenario-v1 default vehicle)
  double payload_mass = 0.283;  // m_L, kg
  double cable_length = 0.668;  // l, m
  double gravity = 9.81;        // g, m/s^2
  // Throws std::invalid_argument naming the first non-positive / non-finite field.
  void validate() const;
};

// External forces besides gravity, thrust and the cable (online parameters), N, world.
struct ExternalForces {
  Eigen::Vector3d on_quad = Eigen::Vector3d::Zero();     // f_Q
  Eigen::Vector3d on_payload = Eigen::Vector3d::Zero();  // f_L
};

// Second-order quantities of one state/input, world frame.
struct Accelerations {
  Eigen::Vector3d quad = Eigen::Vector3d::Zero();     // a_Q, m/s^2
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();  // a_L, m/s^2
  Eigen::Vector3d cable = Eigen::Vector3d::Zero();    // rho_ddot, 1/s^2
  double tension = 0;                                 // T, N (negative: the cable would go slack)
};

class PayloadModel {
 public:
  explicit PayloadModel(const ModelParams& params);  // validates

  const ModelParams& params() const { return params_; }

  Accelerations accelerations(const State& x, const Input& u, const ExternalForces& forces) const;
  // Continuous dynamics x_dot = f(x, u, p).
  State derivative(const State& x, const Input& u, const ExternalForces& forces) const;
  // f and its analytic Jacobians A = df/dx, B = df/du (any of the outputs may be null).
  void linearize(const State& x, const Input& u, const ExternalForces& forces, State* x_dot, StateJacobian* a,
                 InputJacobian* b) const;

  // One classical RK4 step of length dt (s), input held constant.
  State rk4_step(const State& x, const Input& u, const ExternalForces& forces, double dt) const;
  // The same step and its exact sensitivities d x+/dx, d x+/du (chain rule through the 4 stages).
  void rk4_step_with_sensitivities(const State& x, const Input& u, const ExternalForces& forces, double dt,
                                   State* next, StateJacobian* a, InputJacobian* b) const;

  // The system hanging still: payload at payload_position, quadrotor l above it, yaw psi (rad).
  State hover_state(const Eigen::Vector3d& payload_position, double yaw) const;
  // Thrust (m_Q + m_L) g, zero rates.
  Input hover_input() const;

 private:
  ModelParams params_;
};

// Error-state calculus on the state manifold (positions etc. additive, attitude on SO(3)).
// Attitude error of a against b: theta = 2 s vec(q_b^* (x) q_a), s = sign of its scalar part
// (so q and -q give the same error); retraction b (+) d uses q_b (x) (sqrt(1-|d/2|^2), d/2),
// its exact inverse while |theta| < 2.
ErrorState state_difference(const State& a, const State& b);  // a (-) b
State state_retract(const State& b, const ErrorState& delta);  // b (+) delta
// d (b (+) delta)/d delta at delta = 0 for the attitude block: 1/2 q_b (x) (0, e_i), 4x3.
Eigen::Matrix<double, 4, 3> attitude_retract_jacobian(const Eigen::Vector4d& q_b);
// d (a (-) b)_attitude / d q_a, 3x4.
Eigen::Matrix<double, 3, 4> attitude_difference_jacobian(const Eigen::Vector4d& q_a, const Eigen::Vector4d& q_b);

}  // namespace autotrans::nmpc
