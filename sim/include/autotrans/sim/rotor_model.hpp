// The propeller model of AutoTrans (section V.C): the collective thrust and body
// torque of the four rotors,
//     [f; tau] = G1 n^2 + G2 n_dot,
// f in N along body z, tau in N m in the body frame (FLU), n the rotor speeds in
// rad/s. G1 holds thrust k_f, lever arms and drag k_m; G2 the reaction torque about
// z of accelerating the rotors (inertia J_p). Rotor order and spin directions as in
// docs/contract.md.
#pragma once

#include <Eigen/Core>

#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::sim {

class RotorModel {
 public:
  explicit RotorModel(const vehicle::RotorParams& params);

  // Rotor positions in the body frame (x forward, y left), m.
  const Eigen::Matrix<double, 2, 4>& positions() const { return positions_; }
  // +1: counter-clockwise seen from above (its drag torque on the body is -z).
  const Eigen::Vector4d& spin() const { return spin_; }
  const Eigen::Matrix4d& g1() const { return g1_; }
  const Eigen::Matrix4d& g2() const { return g2_; }

  // [f; tau] for speeds n and accelerations n_dot.
  Eigen::Vector4d wrench(const Eigen::Vector4d& speeds, const Eigen::Vector4d& accelerations) const {
    return g1_ * speeds.cwiseProduct(speeds) + g2_ * accelerations;
  }
  // Squared speeds that produce [f; tau] in steady state (G1^-1), unclamped.
  Eigen::Vector4d squared_speeds_for(const Eigen::Vector4d& wrench) const { return g1_inverse_ * wrench; }

  const vehicle::RotorParams& params() const { return params_; }

 private:
  vehicle::RotorParams params_;
  Eigen::Matrix<double, 2, 4> positions_;
  Eigen::Vector4d spin_;
  Eigen::Matrix4d g1_, g2_, g1_inverse_;
};

}  // namespace autotrans::sim
