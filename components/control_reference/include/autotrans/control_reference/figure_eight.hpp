// The figure-eight of the AutoTrans control ablation (Table II), for the payload:
// a lemniscate of Gerono in the horizontal plane at a fixed height,
//     x_L(t) = c + A (sin theta(t), 1/2 sin(2 theta(t)), 0),
// c the centre (and the start and end point), A the amplitude (m), theta the phase.
// theta_dot ramps smoothly from 0 to omega, stays there for `laps` periods
// 2 pi / omega, and ramps back to 0:
//     theta_dot = omega sigma(t / T_r)           on the ramp-in  [0, T_r],
//     theta_dot = omega                          in the middle,
//     theta_dot = omega sigma((T - t) / T_r)     on the ramp-out [T - T_r, T],
// sigma(s) = 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7 (C3 smooth step), so the phase and
// with it the path are C4 in time and start and end at rest.
//
// Speed and acceleration at constant theta_dot = omega (derived here):
//     v = A omega (cos theta, cos 2 theta),   |v|^2 = A^2 omega^2 (cos^2 theta + cos^2 2 theta)
//       -> max sqrt(2) A omega at theta = k pi;
//     a = -A omega^2 (sin theta, 2 sin 2 theta),
//     |a|^2 = A^2 omega^4 (s + 16 s (1 - s)), s = sin^2 theta  -> max at s = 17/32:
//     |a|max = 17/8 A omega^2.
// Hence for a requested (v_max, a_max):
//     omega = 8 sqrt(2) a_max / (17 v_max),   A = v_max / (sqrt(2) omega).
// The ramps are long enough (default half a period) that their tangential
// acceleration never pushes |a| above a_max (tested).
#pragma once

#include <Eigen/Core>

#include "autotrans/planner/trajectory.hpp"

namespace autotrans::control_reference {

struct FigureEightParams {
  double max_speed = 1.5;           // v_max, m/s, > 0
  double max_acceleration = 2.1;    // a_max, m/s^2, > 0
  Eigen::Vector3d centre = Eigen::Vector3d(0, 0, 1);  // m, world; start and end of the path
  double laps = 1.0;                // periods at full speed, > 0
  double ramp_periods = 0.5;        // ramp duration T_r in periods 2 pi / omega, > 0
  // The total phase is 2 pi (laps + ramp_periods); it ends at the centre only when
  // laps + ramp_periods is a multiple of 1/2 (validated).
  double piece_duration = 0.05;     // s, length of one polynomial piece of trajectory()
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class FigureEight {
 public:
  explicit FigureEight(const FigureEightParams& params);  // validates

  double amplitude() const { return amplitude_; }     // A, m
  double frequency() const { return frequency_; }     // omega, rad/s
  double ramp_time() const { return ramp_time_; }     // T_r, s
  double duration() const { return duration_; }       // T, s
  const FigureEightParams& params() const { return params_; }

  // d^order x_L / dt^order (order 0..5) at time t in [0, duration] (clamped), exact.
  Eigen::Vector3d derivative(double t, int order) const;
  // The path as degree-7 polynomial pieces of params.piece_duration: each piece
  // matches position, velocity, acceleration and jerk at both of its ends (Hermite),
  // so the pieces join C3.
  planner::PayloadTrajectory trajectory() const;

 private:
  // theta and its derivatives 1..5 at t: out[0..5].
  void phase(double t, double out[6]) const;

  FigureEightParams params_;
  double amplitude_ = 0, frequency_ = 0, ramp_time_ = 0, duration_ = 0;
};

}  // namespace autotrans::control_reference
