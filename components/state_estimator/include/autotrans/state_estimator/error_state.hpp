// The process and measurement models of the state estimator (state_estimator.hpp),
// with their exact Jacobians, as free functions so they can be tested on their own.
// Derivation: docs/state_estimator.md. World frame ENU (z up), quadrotor body frame
// FLU, cable frame of cable_frame.hpp; SI units (m, m/s, m/s^2, rad, rad/s, s).
//
// Quadrotor (error-state EKF, 16 nominal / 15 error states)
//   nominal  x = (p, v, q, b_g, b_a): position, velocity (world), attitude q (body ->
//            world, R = R(q)), gyro bias and accelerometer bias (body);
//   error    dx = (dp, dv, dtheta, db_g, db_a), the attitude error on the right:
//            q_true = q (x) Exp(dtheta)  (dtheta in the body frame);
//   boxplus  x [+] dx = (p + dp, v + dv, q (x) Exp(dtheta), b_g + db_g, b_a + db_a).
//   Continuous model, gyro w_m and specific force f_m (body):
//     p' = v,  v' = R (f_m - b_a - n_a) - g e_z,  q' = q (x) [0, w_m - b_g - n_g] / 2,
//     b_g' = n_bg,  b_a' = n_ba   (white n_*, densities of ImuNoiseDensities).
//   Discrete step from sample u0 (time t0) to u1 (t1 = t0 + dt):
//     w   = (w_m0 + w_m1) / 2 - b_g,        phi = w dt,      R1 = R0 Exp(phi),
//     a0  = f_m0 - b_a,  a1 = f_m1 - b_a    (body, at t0 and t1),
//     v1  = v0 + dt/2 (R0 a0 + R1 a1) - g dt e_z                (trapezoid),
//     p1  = p0 + v0 dt + dt^2 (R0 a0 / 3 + R1 a1 / 6) - g dt^2/2 e_z
//           (exact for a world acceleration linear in time).
//   Its Jacobian F = d dx1 / d dx0 (exact, J_r the right Jacobian of SO(3)):
//     dtheta1 = Exp(phi)^T dtheta0 - J_r(phi) dt db_g
//     dv1 = dv0 - dt/2 (R0 [a0]x dtheta0 + R1 [a1]x dtheta1 + (R0 + R1) db_a)
//     dp1 = dp0 + dt dv0 - dt^2 (R0 [a0]x dtheta0 / 3 + R1 [a1]x dtheta1 / 6
//                                  + (R0 / 3 + R1 / 6) db_a)
//   Process noise (white acceleration n_a entering v, discretised exactly):
//     Q_pp = s_a^2 dt^3/3 I, Q_pv = s_a^2 dt^2/2 I, Q_vv = s_a^2 dt I,
//     Q_thth = s_g^2 dt I, Q_bg = s_bg^2 dt I, Q_ba = s_ba^2 dt I.
//
// Payload (EKF, 12 states: p_L, v_L, b_c = cable accelerometer bias in the cable
// frame, r = the TRUE cable mount in the body frame, estimated)
//   a = C(d) (f_c - b_c) - g e_z,  d = p_L - (p_Q + R r),  C the cable frame of d
//   (cable_frame.hpp) and (p_Q, R) the quadrotor at the sample (QuadPose, an input).
//   The same trapezoid as above; C1 at the second sample is the frame of the
//   predicted position p_L + v_L dt + a0 dt^2/2:
//     v1 = v0 + dt/2 (a0 + a1),  p1 = p0 + v0 dt + dt^2 (a0/3 + a1/6),  b_c, r constant.
//   Jacobian, with J_k = d(C(d) f')/d d at (d_k, f'_k = f_k - b_c) (cable_frame_jacobian):
//     da0 = J0 (dp - R0 dr) - C0 db_c,
//     dp_pred = dp + dt dv + dt^2/2 da0,
//     da1 = J1 (dp_pred - R1 dr) - C1 db_c,
//     dv1 = dv + dt/2 (da0 + da1),  dp1 = dp + dt dv + dt^2 (da0/3 + da1/6).
//   (The p_L columns are the pendulum: a lateral error e tilts the frame by e/|d|.)
//   Taut cable of known length l: the pseudo-measurement l = |d| at a node,
//     H = [rho^T  0  0  -rho^T R],  rho = d/|d|.
//
// Motion capture, a sample stamped t_m applied at the last history node t_i <= t_m,
// tau = t_m - t_i (less than one IMU period unless the IMU lags):
//   quadrotor  p(t_m) = p + v tau + (R a_b - g e_z) tau^2/2,   a_b = f_m - b_a,
//              q(t_m) = q (x) Exp(w tau),                      w = w_m - b_g,
//              residual r = (p_m - p(t_m), Log(q(t_m)^-1 (x) q_m)),
//              H = [ I  tau I  -tau^2/2 R [a_b]x     0              -tau^2/2 R ]
//                  [ 0  0      Exp(w tau)^T          -tau J_r(w tau)  0         ];
//   payload    p_L(t_m) = p_L + v_L tau + (C (f_c - b_c) - g e_z) tau^2/2,
//              H = [ I + tau^2/2 J   tau I   -tau^2/2 C   -tau^2/2 J R ].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace autotrans::state_estimator {

// One IMU reading, stamped with the time it was sampled.
struct ImuSample {
  double stamp = 0;                                             // s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s, sensor frame
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // specific force, m/s^2, sensor frame
};

// Continuous-time noise densities of one IMU (the convention of sim/sensors.hpp:
// per-sample white noise sigma = density sqrt(rate), bias step = walk sqrt(dt)).
struct ImuNoiseDensities {
  double gyro_noise_density = 1.7e-4;  // rad/s/sqrt(Hz)
  double gyro_bias_walk = 2.0e-5;      // rad/s^2/sqrt(Hz)
  double accel_noise_density = 2.0e-3; // m/s^2/sqrt(Hz)
  double accel_bias_walk = 3.0e-3;     // m/s^3/sqrt(Hz)
};

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector9d = Eigen::Matrix<double, 9, 1>;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Vector15d = Eigen::Matrix<double, 15, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix15d = Eigen::Matrix<double, 15, 15>;

// Offsets of the blocks in the quadrotor error state.
inline constexpr int kPos = 0, kVel = 3, kAtt = 6, kGyroBias = 9, kAccelBias = 12;
// ... and in the payload state.
inline constexpr int kPayloadPos = 0, kPayloadVel = 3, kCableBias = 6, kCableMount = 9;

// --- SO(3) -----------------------------------------------------------------
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
// Exp: rotation vector -> unit quaternion (exact, with a series near zero).
Eigen::Quaterniond so3_exp(const Eigen::Vector3d& phi);
// Log: unit quaternion -> rotation vector of angle in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Quaterniond& q);
// Right Jacobian: Exp(phi + d) ~ Exp(phi) Exp(J_r(phi) d).
Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi);

// --- quadrotor -------------------------------------------------------------
struct QuadNominal {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // p, m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     // v, m/s, world
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // q, body -> world
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();    // b_g, rad/s, body
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   // b_a, m/s^2, body
};

QuadNominal boxplus(const QuadNominal& x, const Vector15d& dx);
// dx with boxplus(b, dx) = a.
Vector15d boxminus(const QuadNominal& a, const QuadNominal& b);

// The step u0 -> u1 (dt = u1.stamp - u0.stamp > 0); F (if given) receives its Jacobian.
QuadNominal propagate_quad(const QuadNominal& x, const ImuSample& u0, const ImuSample& u1, double gravity,
                           Matrix15d* jacobian);
// Adds Q(dt) to P.
void add_quad_process_noise(Matrix15d& covariance, double dt, const ImuNoiseDensities& noise);

struct QuadMocapModel {
  Eigen::Vector3d position;          // predicted p(t_m)
  Eigen::Quaterniond attitude;       // predicted q(t_m)
  Eigen::Matrix<double, 6, 15> jacobian;
};
// x at the node of IMU sample u, extrapolated by tau >= 0.
QuadMocapModel quad_mocap_model(const QuadNominal& x, const ImuSample& u, double tau, double gravity);
Vector6d quad_mocap_residual(const QuadMocapModel& model, const Eigen::Vector3d& position,
                             const Eigen::Quaterniond& attitude);

// --- payload ---------------------------------------------------------------
struct PayloadNominal {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // p_L, m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();     // v_L, m/s, world
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   // b_c, m/s^2, cable frame
  Eigen::Vector3d mount = Eigen::Vector3d::Zero();        // r, m, body: the true cable mount (estimated)
};

// The quadrotor at a payload sample (from the quadrotor filter; an input of the payload's).
struct QuadPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // p_Q, m, world
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); // R, body -> world
};

// Cables shorter than this have no direction: the hanging frame is used, not differentiated.
inline constexpr double kShortestCable = 1e-6;  // m

// d = p - (p_Q + R r): from the (estimated) mount to the payload position p, world.
inline Eigen::Vector3d cable_vector(const Eigen::Vector3d& payload_position, const QuadPose& quad,
                                    const Eigen::Vector3d& mount) {
  return payload_position - (quad.position + quad.rotation * mount);
}
// The cable frame of x's cable (cable_frame.hpp).
Eigen::Matrix3d payload_cable_frame(const PayloadNominal& x, const QuadPose& quad);

// World acceleration (gravity removed) of the payload from a cable accelerometer reading.
inline Eigen::Vector3d payload_acceleration(const Eigen::Matrix3d& frame, const Eigen::Vector3d& specific_force,
                                            const Eigen::Vector3d& bias, double gravity) {
  return frame * (specific_force - bias) - gravity * Eigen::Vector3d::UnitZ();
}

// The step from f0 (quadrotor quad0) to f1 (quad1) over dt; F (if given) receives its Jacobian.
PayloadNominal propagate_payload(const PayloadNominal& x, const QuadPose& quad0, const Eigen::Vector3d& specific_force0,
                                 const QuadPose& quad1, const Eigen::Vector3d& specific_force1, double dt,
                                 double gravity, Matrix12d* jacobian);
// Adds the white acceleration (density accel_noise_density) and the bias walk; r is constant.
void add_payload_process_noise(Matrix12d& covariance, double dt, double accel_noise_density,
                               double accel_bias_walk);

struct PayloadMocapModel {
  Eigen::Vector3d position;          // predicted p_L(t_m)
  Eigen::Matrix<double, 3, 12> jacobian;
};
// x at the node of cable sample f with the quadrotor at quad, extrapolated by tau >= 0.
PayloadMocapModel payload_mocap_model(const PayloadNominal& x, const QuadPose& quad,
                                      const Eigen::Vector3d& specific_force, double tau, double gravity);

// The rate of the NOMINAL-mount cable direction from the cable gyro. The gyro gives the
// angular velocity of the true cable, w = C w_c (world; no spin about the cable), so the
// taut true cable d_t = p_L - (p_Q + R r) turns as d_t' = w x d_t. The nominal cable
// d_n = d_t + R (r - r_mount) moves as d_n' = w x d_t + R (w_Q x (r - r_mount)), w_Q the
// body rates, and its direction rho = d_n / |d_n| turns at (d_n' - rho (rho . d_n')) / |d_n|.
// With r = r_mount this is w x rho; without the second term a mount offset would pass
// the body rates into the nominal cable's rate (w_Q |r - r_mount| / l).
Eigen::Vector3d nominal_cable_rate_from_gyro(const Eigen::Vector3d& cable_rate_world, const Eigen::Vector3d& true_cable,
                                             const Eigen::Vector3d& nominal_cable, const Eigen::Matrix3d& rotation,
                                             const Eigen::Vector3d& body_rates, const Eigen::Vector3d& mount_offset);

struct CableLengthModel {
  double length;                     // |d|, m
  Eigen::Matrix<double, 1, 12> jacobian;
};
CableLengthModel cable_length_model(const PayloadNominal& x, const QuadPose& quad);

}  // namespace autotrans::state_estimator
