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
// Payload (EKF, 9 states: p_L, v_L, b_c = cable accelerometer bias in the cable frame)
//   a = C (f_c - b_c) - g e_z with C the cable frame of the estimated cable direction
//   at the sample (an input of the step, not differentiated: see the doc); the same
//   trapezoid as above with C0, C1 in place of R0, R1 and no rotation state:
//     v1 = v0 + dt/2 (a0 + a1),  p1 = p0 + v0 dt + dt^2 (a0/3 + a1/6),
//     d v1 / d b_c = -dt/2 (C0 + C1),  d p1 / d b_c = -dt^2 (C0/3 + C1/6).
//
// Motion capture, a sample stamped t_m applied at the last history node t_i <= t_m,
// tau = t_m - t_i (less than one IMU period unless the IMU lags):
//   quadrotor  p(t_m) = p + v tau + (R a_b - g e_z) tau^2/2,   a_b = f_m - b_a,
//              q(t_m) = q (x) Exp(w tau),                      w = w_m - b_g,
//              residual r = (p_m - p(t_m), Log(q(t_m)^-1 (x) q_m)),
//              H = [ I  tau I  -tau^2/2 R [a_b]x     0              -tau^2/2 R ]
//                  [ 0  0      Exp(w tau)^T          -tau J_r(w tau)  0         ];
//   payload    p_L(t_m) = p_L + v_L tau + (C (f_c - b_c) - g e_z) tau^2/2,
//              H = [ I  tau I  -tau^2/2 C ].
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
using Vector15d = Eigen::Matrix<double, 15, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix15d = Eigen::Matrix<double, 15, 15>;

// Offsets of the blocks in the quadrotor error state.
inline constexpr int kPos = 0, kVel = 3, kAtt = 6, kGyroBias = 9, kAccelBias = 12;
// ... and in the payload state.
inline constexpr int kPayloadPos = 0, kPayloadVel = 3, kCableBias = 6;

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
};

// World acceleration (gravity removed) of the payload from a cable accelerometer reading.
inline Eigen::Vector3d payload_acceleration(const Eigen::Matrix3d& frame, const Eigen::Vector3d& specific_force,
                                            const Eigen::Vector3d& bias, double gravity) {
  return frame * (specific_force - bias) - gravity * Eigen::Vector3d::UnitZ();
}

// The step from f0 (cable frame C0) to f1 (C1) over dt; F (if given) receives its Jacobian.
PayloadNominal propagate_payload(const PayloadNominal& x, const Eigen::Matrix3d& frame0,
                                 const Eigen::Vector3d& specific_force0, const Eigen::Matrix3d& frame1,
                                 const Eigen::Vector3d& specific_force1, double dt, double gravity,
                                 Matrix9d* jacobian);
void add_payload_process_noise(Matrix9d& covariance, double dt, double accel_noise_density,
                               double accel_bias_walk);

struct PayloadMocapModel {
  Eigen::Vector3d position;          // predicted p_L(t_m)
  Eigen::Matrix<double, 3, 9> jacobian;
};
PayloadMocapModel payload_mocap_model(const PayloadNominal& x, const Eigen::Matrix3d& frame,
                                      const Eigen::Vector3d& specific_force, double tau, double gravity);

}  // namespace autotrans::state_estimator
