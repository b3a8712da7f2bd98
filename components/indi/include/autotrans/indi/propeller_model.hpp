// The propeller model of AutoTrans (section V.B, eq. "propeller_model"): collective
// thrust f (N, along body z) and body torque tau (N m, body frame FLU) of the four
// rotors,
//     [f; tau] = G1 n^2 + G2 n_dot,
// n the rotor speeds (rad/s), n^2 element-wise, n_dot their rate (rad/s^2).
//
// Rotor order and spin (docs/contract.md): 0 front-right, 1 rear-left,
// 2 front-left, 3 rear-right ("X"); 0 and 1 spin counter-clockwise seen from above
// (spin s = +1), 2 and 3 clockwise (s = -1). Rotor i sits at
// (x_i, y_i) = (sx_i a cos beta, sy_i a sin beta) with sx = (+,-,+,-), sy = (-,+,+,-).
//   thrust  k_f n_i^2 along +z at (x_i, y_i, 0) -> torque (y_i, -x_i, 0) k_f n_i^2
//   drag    a rotor spinning with s_i turns the body the other way: -s_i k_m n_i^2
//   inertia accelerating it takes the reaction -s_i J_p n_dot_i about z
// so column i of G1 is k_f (1, y_i, -x_i, 0) + (0, 0, 0, -s_i k_m) and column i of
// G2 is (0, 0, 0, -s_i J_p).
//
// For this symmetric layout the spin vector s spans the null space of the first
// three rows of G1 (s . 1 = s . x = s . y = 0): squared speeds can move along s
// without changing thrust, roll or pitch torque. RotorAllocator relies on it.
#pragma once

#include <Eigen/Core>

namespace autotrans::indi {

struct PropellerParams {
  double thrust_coefficient = 0;  // k_f, N / (rad/s)^2: f_i = k_f n_i^2
  double drag_coefficient = 0;    // k_m, N m / (rad/s)^2: yaw drag k_m n_i^2
  double arm_length = 0;          // a, m, centre of mass to each rotor axis
  double arm_angle = 0;           // beta, rad, between body x and the front arms, in (0, pi/2)
  double rotor_inertia = 0;       // J_p, kg m^2, motor bell + propeller (>= 0)
  double time_constant = 0;       // tau_m, s, motor: n_dot = (n_cmd - n) / tau_m
  double min_speed = 0;           // rad/s, lowest command while armed (>= 0)
  double max_speed = 0;           // rad/s, > min_speed
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class PropellerModel {
 public:
  explicit PropellerModel(const PropellerParams& params);

  const Eigen::Matrix4d& g1() const { return g1_; }
  const Eigen::Matrix4d& g2() const { return g2_; }
  const Eigen::Matrix4d& g1_inverse() const { return g1_inverse_; }
  // s_i: +1 counter-clockwise seen from above.
  const Eigen::Vector4d& spin() const { return spin_; }
  const PropellerParams& params() const { return params_; }

  // [f; tau] = G1 n^2 + G2 n_dot.
  Eigen::Vector4d wrench(const Eigen::Vector4d& speeds, const Eigen::Vector4d& accelerations) const {
    return g1_ * speeds.cwiseProduct(speeds) + g2_ * accelerations;
  }
  // f = k_f sum n_i^2, N.
  double collective_thrust(const Eigen::Vector4d& speeds) const {
    return params_.thrust_coefficient * speeds.squaredNorm();
  }

 private:
  PropellerParams params_;
  Eigen::Vector4d spin_;
  Eigen::Matrix4d g1_, g2_, g1_inverse_;
};

}  // namespace autotrans::indi
