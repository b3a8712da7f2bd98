// Rotor speed commands (rad/s) for a demanded collective thrust and body torque
// [f; tau] (N, N m, body frame FLU), within the rotor speed limits.
//
// INDI form (AutoTrans section V.C, the equation after eq. "indi"): solve
//     w = G1 n^2 + G2 (n - n_f) / tau_m
// for n, n_f the current (filtered) rotor speeds: the motor is first order, so a
// command n gives n_dot = (n - n_f) / tau_m and the G2 yaw reaction with it.
// Steady form (plain rate controller): w = G1 n^2, i.e. n^2 = G1^-1 w.
//
// Exact solution (no linearisation). With u = n^2, rows 0-2 (f, tau_x, tau_y) only
// involve G1 and are linear in u; their solutions form the line
//     u(lambda) = p + lambda s,   p = G1^-1 [f, tau_x, tau_y, 0],
// s the spin vector (null space of rows 0-2, s . p = 0; see propeller_model.hpp).
// The yaw row becomes one scalar equation in lambda:
//     tau_z(lambda) = -4 k_m lambda - c sum_i s_i (sqrt(p_i + lambda s_i) - n_f,i),
// c = J_p / tau_m (0 in the steady form). It is strictly decreasing in lambda, so it
// has one root, found by Newton's method safeguarded by bisection (closed form
// when c = 0). The G2 term is linear in n, the G1 term linear in n^2; along the
// line both are handled exactly.
//
// Saturation, priority thrust > roll/pitch > yaw:
//  1. f is clamped to [4 k_f n_min^2, 4 k_f n_max^2]; otherwise it is kept exactly.
//  2. The limits n_min^2 <= u_i <= n_max^2 confine lambda to an interval whose ends
//     shift linearly with (tau_x, tau_y). If it is empty, roll and pitch torque are
//     scaled by the largest beta in [0, 1] that makes it non-empty (closed form:
//     each pair of bounds is one linear inequality in beta). Their ratio stays.
//  3. Yaw is reduced first: lambda is clamped to the interval, so tau_z becomes
//     the achievable value nearest to the demand.
// No integrator lives here or in the controllers, so there is nothing to wind up.
#pragma once

#include <Eigen/Core>

#include "autotrans/indi/propeller_model.hpp"

namespace autotrans::indi {

struct Allocation {
  Eigen::Vector4d rotor_speeds = Eigen::Vector4d::Zero();  // n, rad/s, within the limits
  Eigen::Vector4d wrench = Eigen::Vector4d::Zero();        // [f; tau] they produce (same form as solved)
  double roll_pitch_scale = 1.0;                           // beta of step 2
  bool thrust_limited = false;
  bool yaw_limited = false;
  bool saturated() const { return thrust_limited || yaw_limited || roll_pitch_scale < 1.0; }
};

class RotorAllocator {
 public:
  explicit RotorAllocator(const PropellerModel& model);

  // INDI form: wrench = G1 n^2 + G2 (n - current_speeds) / tau_m.
  Allocation allocate(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds) const;
  // INDI form with the motor time constant and a scale on G2 given per call (an
  // online estimate of tau_m, a reduced reaction term):
  //     wrench = G1 n^2 + scale G2 (n - current_speeds) / time_constant,
  // time_constant > 0, scale >= 0 (0 is the steady form).
  Allocation allocate(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds, double time_constant,
                      double scale) const;
  // Steady form: wrench = G1 n^2.
  Allocation allocate_steady(const Eigen::Vector4d& wrench) const;

  const PropellerModel& model() const { return model_; }

 private:
  // c = scale J_p / tau_m, or 0 for the steady form (current_speeds then unused).
  Allocation solve(const Eigen::Vector4d& wrench, const Eigen::Vector4d& current_speeds, double c) const;
  double max_roll_pitch_scale(const Eigen::Vector4d& p_thrust, const Eigen::Vector4d& p_roll_pitch) const;
  double solve_yaw(const Eigen::Vector4d& p, const Eigen::Vector4d& current_speeds, double c, double target,
                   double lower, double upper) const;

  PropellerModel model_;
};

}  // namespace autotrans::indi
