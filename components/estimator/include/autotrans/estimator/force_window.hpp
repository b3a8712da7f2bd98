// The sliding-window cost of the external-force estimator (AutoTrans section V.B).
// World frame ENU (z up), SI units: forces in N, accelerations in m/s^2.
//
// Dynamics with external forces f_Q (on the quadrotor) and f_L (on the payload),
// cable tension T >= 0 pulling the quadrotor along rho (unit vector quadrotor ->
// payload) and the payload along -rho, thrust vector t = f R e_z:
//     m_Q a_Q = t - m_Q g e_z + T rho + f_Q
//     m_L a_L =   - m_L g e_z - T rho + f_L
// Residuals of one sample (derived here; the paper's printed r_1 drops the thrust and
// flips a sign, its r_2 has the sign of the bracket flipped):
//     r1 = f_Q + f_L - s,     s = m_Q (a_Q + g e_z) + m_L (a_L + g e_z) - t   (sum: T cancels)
//     r2 = P (f_Q - u),       u = m_Q (a_Q + g e_z) - t,  P = I - rho rho^T
//                             (quadrotor equation across the cable: P removes T rho)
//     r3 = rho . f_L          (the force along the cable is unobservable; it is
//                             assigned to the quadrotor, paper: f_L . rho = 0)
// Per sample these are 6 independent equations in 6 unknowns; the exact solution is
//     f_Q = P u + rho rho^T s,   f_L = P (s - u).
//
// Window cost over the valid samples i (paper eq. after the residuals), each force
// sample f^i its own unknown:
//     J = sum_i [H_d(|r1^i|) + H_d(|r2^i|) + H_d(|r3^i|)]
//       + k_r sum_i [H_dr(|f_Q^i - mean f_Q|) + H_dr(|f_L^i - mean f_L|)],
// H_d the Huber loss on a block's norm: |r|^2/2 for |r| <= d, d (|r| - d/2) beyond.
// Its gradient is psi(r) = r min(1, d/|r|). Through the means,
//     dJ_reg/df^j = k_r (psi(f^j - mean) - (1/n) sum_i psi(f^i - mean)).
// With k_r d_r > d a corrupted sample moves its residual, not its force (the
// residual's pull is capped at d, the regulariser's at k_r d_r). At the optimum the
// residual gradients sum to zero over the window, so each outlier biases the
// estimate by at most about d / (number of clean samples); plain least squares
// lets it pull in proportion to its error.
//
// Unknowns x: 6 per slot, [f_Q; f_L] of slot k at x.segment<6>(6 k); invalid
// (not yet filled) slots contribute nothing and get zero gradient.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace autotrans::estimator {

// One (already filtered) measurement, world frame.
struct WindowSample {
  Eigen::Vector3d quad_acceleration = Eigen::Vector3d::Zero();     // a_Q, m/s^2
  Eigen::Vector3d payload_acceleration = Eigen::Vector3d::Zero();  // a_L, m/s^2
  Eigen::Vector3d cable_direction = -Eigen::Vector3d::UnitZ();     // rho, unit
  Eigen::Vector3d thrust = Eigen::Vector3d::Zero();                // t = f R e_z, N
};

struct ForceWindowParams {
  double quad_mass = 0;                  // m_Q, kg
  double payload_mass = 0;               // m_L, kg
  double gravity = 9.81;                 // g, m/s^2
  int size = 20;                         // samples in the window
  double huber_threshold = 0.1;          // d, N, residual blocks (above the filtered noise)
  double regularization = 10.0;          // k_r, dimensionless
  double regularization_threshold = 1.0; // d_r, N, deviation from the window mean
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class ForceWindow {
 public:
  explicit ForceWindow(const ForceWindowParams& params);

  // Overwrites the oldest slot; returns its index.
  int push(const WindowSample& sample);
  void clear();

  int capacity() const { return params_.size; }
  int count() const { return count_; }    // valid slots
  int newest() const { return newest_; }  // slot of the last push, -1 when empty
  int dimension() const { return 6 * params_.size; }
  const ForceWindowParams& params() const { return params_; }

  // J(x) and its gradient (gradient resized by the caller to dimension()). No allocation.
  double cost(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const;
  // Mean [f_Q; f_L] over the valid slots of x.
  Eigen::Matrix<double, 6, 1> mean(const Eigen::VectorXd& x) const;
  // The exact solution of one slot's residuals (formula in the header).
  Eigen::Matrix<double, 6, 1> exact_forces(int slot) const;

 private:
  // Per slot: s, u and rho of the header.
  struct Slot {
    Eigen::Vector3d total_force;  // s: what f_Q + f_L must be
    Eigen::Vector3d quad_force;   // u: f_Q up to the tension along rho
    Eigen::Vector3d cable_direction;
  };
  ForceWindowParams params_;
  std::vector<Slot> slots_;
  int count_ = 0, newest_ = -1;
};

// Huber loss of a block's norm and its gradient psi (written into gradient).
double huber(const Eigen::Vector3d& residual, double threshold, Eigen::Vector3d& gradient);

}  // namespace autotrans::estimator
