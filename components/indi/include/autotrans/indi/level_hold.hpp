// The rate loop's own failsafe (docs/reliability.md): what autotrans-indi flies when the
// NMPC's rate_thrust_command is older than its age limit (NMPC gone), and what it flies
// when the state is too (state gone). Like a flight controller's offboard-loss failsafe it
// levels the vehicle, stops turning, and either holds the altitude it had when the hold
// began or, with no state to hold it by, descends at a stated speed. It produces the
// RateCommand the INDI loop (or the rate PID) then tracks, in place of the NMPC's.
//
// World frame ENU (gravity along -e_z), body FLU, SI units; R the attitude (body to
// world), z_B = R e_z, tilt = acos(z_B . e_z).
//   Levelling:  omega_r = k_level R^T (z_B x e_z), per axis clamped to +-max_rate.
//               |z_B x e_z| = sin tilt and its axis turns z_B onto e_z; R^T puts it in the
//               body frame. Its body-z part is zero (z_B x e_z is orthogonal to z_B), so
//               the heading is not turned.
//   Thrust:     f = m (g + a_z) / max(z_B . e_z, min_cos_tilt), clamped to
//               [thrust_min, thrust_max], so that the vertical acceleration is a_z.
//   Holding (state fresh):  a_z = k_p e + k_i integral(e) - k_d v_z, e = z_hold - z,
//               z_hold the quadrotor's height at the first hold() after reset(); the
//               integral's share is bounded by integral_limit (an unknown payload weight).
//   Descending (no state):  a_z = k_d (v_r - v_z), v_r = 0 for the first descent_delay
//               seconds without state (a short dropout costs no height), then
//               -descent_speed. The attitude is the last
//               state's, propagated by the gyro (q <- q exp(omega dt / 2), body rates); the
//               velocity v the last state's, integrated from the accelerometer:
//               dv/dt = R f - g e_z, f the specific force in the body frame.
//   Braking (no state, the first brake_duration seconds): the horizontal velocity on that
//               integration is brought to rest, a_h = -k_brake v_h with |a_h| clamped to
//               max_brake_acceleration; the levelling then turns z_B onto
//               z_d = (a_h, g + a_z) / |(a_h, g + a_z)| instead of e_z:
//               omega_r = k_level R^T (z_B x z_d). After brake_duration the integrated
//               velocity has drifted too far (accelerometer bias) to brake on: a_h = 0.
//               Without it the vehicle would coast blind at the speed it had when the
//               state was lost (docs/reliability.md).
// m is the quadrotor and the nominal payload: the cable's pull at rest is the payload's
// weight, so a hanging payload is held, and the integral takes up an unknown weight.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autotrans/indi/rate_loop.hpp"

namespace autotrans::indi {

struct LevelHoldParams {
  double mass = 0;              // m, kg: quadrotor + nominal payload, > 0
  double gravity = 9.81;        // g, m/s^2, > 0
  double level_gain = 4.0;      // k_level, 1/s, > 0 (tilt halves in about 0.17 s)
  double max_rate = 2.0;        // rad/s per body axis, > 0
  double position_gain = 4.0;   // k_p, 1/s^2, >= 0
  double velocity_gain = 4.0;   // k_d, 1/s, > 0 (with k_p 4: critically damped, 2 rad/s)
  double integral_gain = 1.0;   // k_i, 1/s^3, >= 0
  double integral_limit = 3.0;  // |k_i integral(e)| <= this, m/s^2, >= 0
  double descent_speed = 0.5;   // m/s, > 0
  double descent_delay = 1.0;   // s without state before the descent starts, >= 0
  double brake_gain = 1.5;      // k_brake, 1/s, >= 0 (0: level without braking)
  double max_brake_acceleration = 2.0;  // m/s^2 (a tilt of 11.5 degrees), >= 0
  double brake_duration = 3.0;  // s without state during which it brakes, >= 0
  double min_cos_tilt = 0.5;    // the thrust's tilt compensation stops at 60 degrees, in (0, 1]
  double thrust_min = 0.5;      // N, >= 0
  double thrust_max = 40.0;     // N, > thrust_min
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class LevelHold {
 public:
  explicit LevelHold(const LevelHoldParams& params);  // validates

  // Forgets the held height, the integral and the descent's clock: the next hold() holds
  // where it is then, the next descend() starts its descent_delay again.
  void reset();

  // With a fresh state (quadrotor attitude, height z and velocity, world): level and hold
  // the height. It also keeps the attitude and velocity from which descend() starts.
  // dt > 0, s.
  RateCommand hold(const Eigen::Quaterniond& attitude, double height, const Eigen::Vector3d& velocity, double dt);

  // Without state: level on the propagated attitude and descend. gyro: body rates, rad/s;
  // specific_force: the accelerometer, m/s^2, body frame. Before any hold() it starts
  // from level and at rest (the participant never flies before a state arrives).
  RateCommand descend(const Eigen::Vector3d& gyro, const Eigen::Vector3d& specific_force, double dt);
  // The same descent on an attitude and v_z known otherwise (a flight controller's own
  // estimate: the simulator bridge's failsafe), nothing propagated and no braking.
  RateCommand descend(const Eigen::Quaterniond& attitude, double vertical_velocity, double dt);

  bool holding() const { return has_hold_height_; }
  double hold_height() const { return hold_height_; }                 // m, valid while holding()
  const Eigen::Quaterniond& attitude() const { return attitude_; }   // the last or propagated one
  const Eigen::Vector3d& velocity() const { return velocity_; }      // m/s, world, idem
  double vertical_velocity() const { return velocity_.z(); }         // m/s, idem
  const LevelHoldParams& params() const { return params_; }

 private:
  // The rates that turn z_B onto the direction of (a_h, g + a_z), and the thrust for a_z,
  // at attitude_.
  RateCommand command(double vertical_acceleration, const Eigen::Vector2d& horizontal_acceleration) const;
  // The descent's reference speed after dt more seconds without state, and its command.
  RateCommand descent_command(double dt);

  LevelHoldParams params_;
  bool has_hold_height_ = false;
  double hold_height_ = 0, integral_ = 0;
  double descent_time_ = 0;  // s in the descent (since the last hold())
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  bool brake_ = false;  // the descent brakes: its velocity came from a state and the gyro's propagation
};

}  // namespace autotrans::indi
