#pragma once
// The nonlinear program of ipopt_backend.hpp, independent of Ipopt: objective,
// constraints and their exact first derivatives as functions of the flat variable
// vector
//   x = [q_0.x, q_0.y, q_0.z, ..., q_{M-2}.z, T_0, ..., T_{M-1}]      (n = 4M - 3)
// Constraint index ((i K + j) P + c): piece i, sample j, constraint c of the list in
// ipopt_backend.hpp, P = 6 + number of bubbles. Then the chord constraints of
// ipopt_backend.hpp: index S P + (k B + b) for bubble b (B bubbles) and the chord from
// sample k to sample k + 1 in time order, k = 0..S-2 (S = M K samples).
//
// Jacobian: a sample of piece i at t = tau T_i (tau = (j + 1/2) / K) depends on x only
// through the piece's coefficients C_i (8 x 3) and T_i. With z_k = p_i^(k)(t) =
// C_i^T beta_k(t) (beta_k the k-th derivative of the monomial basis) and g_k = dc/dz_k,
//   dc/dC_i = sum_k beta_k(t) g_k^T,   dc/dT_i|explicit = tau sum_k g_k . z_{k+1}
// (dt/dT_i = tau), and dc/dx = sum_{rows r, axes a} dc/dC_{r,a} dC_{r,a}/dx + explicit.
// The sensitivity dC/dx (24M x n) is computed once per point with 24M adjoint calls of
// Minco::propagate_gradient (one per coefficient, unit cost on it), so the Jacobian
// costs O(M^2 + M K P n). Offline use: sized buffers are reused, no real-time claims.
#include <Eigen/Core>

#include <vector>

#include "autotrans/planner/ipopt_backend.hpp"
#include "smooth_distance.hpp"

namespace autotrans::planner {

class MincoNlp {
 public:
  static constexpr int kLimitConstraints = 6;  // thrust upper/lower, tilt, speed, accel, taut

  // problem.validate() must have passed; keeps a copy of everything but the Esdf.
  explicit MincoNlp(const IpoptProblem& problem);

  int pieces() const { return pieces_; }
  int variables() const { return 4 * pieces_ - 3; }
  int constraints_per_sample() const { return kLimitConstraints + static_cast<int>(bubbles_.size()); }
  int samples() const { return pieces_ * samples_per_piece_; }
  int sample_constraints() const { return samples() * constraints_per_sample(); }
  int chords() const { return (samples() - 1) * static_cast<int>(bubbles_.size()); }
  int constraints() const { return sample_constraints() + chords(); }
  double min_duration() const { return min_duration_; }

  // x from points (3 x (M-1)) and durations (M), and back.
  Eigen::VectorXd pack(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations) const;
  void unpack(const double* x, Eigen::Matrix3Xd& points, Eigen::VectorXd& durations) const;

  // All functions take x of size variables(). They return false when the trajectory is
  // not defined there (a duration <= 0) or a value is not finite.
  // J + rho_T sum T.
  bool objective(const double* x, double& value);
  bool objective_gradient(const double* x, double* gradient);
  bool constraint_values(const double* x, double* values);
  // Dense, row-major: jacobian[r * n + k] = d c_r / d x_k.
  bool constraint_jacobian(const double* x, double* jacobian);

  // Snap energy J at x (NaN where the trajectory is not defined).
  double energy(const double* x);
  // max(0, max_r c_r, max_i (min_duration - T_i)) at x (+inf where a value is not finite).
  double max_violation(const double* x);

 private:
  // Gradient of each sample constraint with respect to z_0..z_4 (position .. snap).
  using SampleGradient = Eigen::Matrix<double, 3, 5>;

  // Loads x into the trajectory if it differs from the loaded one; false if invalid.
  bool load(const double* x);
  // dC/dx for the loaded x (once per point).
  void update_sensitivity();
  // Constraint values of sample `sample` into values[0..P), and their gradients if given;
  // records its bubble centres, distances and distance gradients for the chords
  // (chord_centres_ / chord_distances_ / chord_by_centre_ at sample B + b), and with
  // gradients each centre's Jacobian by the payload acceleration (centre_by_acceleration_).
  void evaluate_sample(int sample, const Eigen::Matrix<double, 3, 6>& derivatives, double* values,
                       SampleGradient* gradients);
  // p_i^(k)(t), k = 0..5, as columns.
  Eigen::Matrix<double, 3, 6> sample_derivatives(int piece, double t) const;
  double sample_tau(int sample) const { return (sample + 0.5) / samples_per_piece_; }
  // Each bubble centre's 3 x n Jacobian d centre / dx at sample `sample` (piece, tau, the
  // basis beta_0..beta_4 and derivatives z there) into chord_jacobians_ (rows 3 (k B + b)),
  // after evaluate_sample with gradients has recorded that sample's centre_by_acceleration_.
  void record_centre_jacobian(int sample, int piece, double tau, const Eigen::Matrix<double, 8, 5>& basis,
                              const Eigen::Matrix<double, 3, 6>& z);
  // Chord constraint values into values[0..chords()), from the centres and distances the
  // samples recorded.
  void chord_values(double* values) const;

  int pieces_;
  int samples_per_piece_;
  double time_weight_;
  double min_duration_;
  double safety_margin_;
  double cos_max_tilt_;
  FeasibilityLimits limits_;
  std::vector<BubbleSpec> bubbles_;
  SmoothDistance distance_;  // C1 interpolant of the problem's Esdf
  FlatnessMap flatness_;
  Minco minco_;

  Eigen::VectorXd loaded_x_;  // the x the trajectory holds (empty: none)
  bool sensitivity_valid_ = false;
  Eigen::Matrix3Xd points_;
  Eigen::VectorXd durations_;
  Eigen::MatrixXd sensitivity_;  // row 3 (8 i + j) + a: d C_{8i+j, a} / dx
  Eigen::MatrixX3d unit_cost_;       // adjoint seed of update_sensitivity (zero but one entry)
  Eigen::VectorXd zero_durations_;
  Eigen::MatrixX3d coefficient_gradient_;
  Eigen::VectorXd duration_gradient_;
  Eigen::Matrix3Xd point_gradient_;
  std::vector<SampleGradient> sample_gradients_;
  std::vector<double> sample_values_;
  std::vector<Eigen::Vector3d> chord_centres_;
  std::vector<double> chord_distances_;
  std::vector<Eigen::Vector3d> chord_by_centre_;
  std::vector<Eigen::Matrix3d> centre_by_acceleration_;  // FlatnessMap::cable_point_jacobian
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> chord_jacobians_;
};

}  // namespace autotrans::planner
