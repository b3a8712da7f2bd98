// Structure-exploiting solver for the stage-wise optimal-control QP
//
//   min  sum_{k<N} ( 1/2 x_k' Q_k x_k + q_k' x_k + 1/2 u_k' R_k u_k + r_k' u_k + u_k' S_k x_k )
//        + 1/2 x_N' Q_N x_N + q_N' x_N
//   s.t. x_{k+1} = A_k x_k + B_k u_k + c_k,  x_0 given,  lower_k <= u_k <= upper_k,
//
// with x in R^21 (the NMPC's error state) and u in R^4. Bounds may be +-infinity
// (component unbounded). Method: primal-dual interior point (Mehrotra predictor-corrector,
// slacks on the bounds) whose Newton systems are equality-constrained LQ problems
// solved by a backward Riccati recursion and a forward rollout, as in HPIPM: the
// barrier adds diag(lambda/s) to R_k. Cost per iteration O(N nx^3); the Riccati
// factorisation is shared by the predictor and corrector solves.
// All workspace is allocated in the constructor; solve() allocates nothing.
// Requires [Q_k S_k'; S_k R_k] positive semidefinite with R_k + B_k' P B_k positive definite.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "autotrans/nmpc/model.hpp"

namespace autotrans::nmpc {

inline constexpr int kQpStateSize = kErrorSize;
inline constexpr int kQpInputSize = kInputSize;

using QpStateVector = Eigen::Matrix<double, kQpStateSize, 1>;
using QpInputVector = Eigen::Matrix<double, kQpInputSize, 1>;
using QpStateMatrix = Eigen::Matrix<double, kQpStateSize, kQpStateSize>;
using QpInputMatrix = Eigen::Matrix<double, kQpInputSize, kQpInputSize>;
using QpStateInputMatrix = Eigen::Matrix<double, kQpStateSize, kQpInputSize>;
using QpInputStateMatrix = Eigen::Matrix<double, kQpInputSize, kQpStateSize>;

// Data of stage k < N.
struct QpStage {
  QpStateMatrix dynamics_state = QpStateMatrix::Identity();      // A_k
  QpStateInputMatrix dynamics_input = QpStateInputMatrix::Zero();  // B_k
  QpStateVector dynamics_offset = QpStateVector::Zero();          // c_k
  QpStateMatrix state_hessian = QpStateMatrix::Zero();            // Q_k (unused at k = 0: x_0 is fixed)
  QpInputMatrix input_hessian = QpInputMatrix::Identity();        // R_k
  QpInputStateMatrix cross_hessian = QpInputStateMatrix::Zero();  // S_k
  QpStateVector state_gradient = QpStateVector::Zero();           // q_k (unused at k = 0)
  QpInputVector input_gradient = QpInputVector::Zero();           // r_k
  QpInputVector input_lower = QpInputVector::Constant(-std::numeric_limits<double>::infinity());
  QpInputVector input_upper = QpInputVector::Constant(std::numeric_limits<double>::infinity());
};

struct QpProblem {
  explicit QpProblem(int horizon);
  int horizon() const { return static_cast<int>(stages.size()); }
  std::vector<QpStage> stages;  // k = 0 .. N-1
  QpStateMatrix terminal_hessian = QpStateMatrix::Zero();  // Q_N
  QpStateVector terminal_gradient = QpStateVector::Zero();  // q_N
  QpStateVector initial_state = QpStateVector::Zero();      // x_0
};

// Primal-dual solution. costate[k] multiplies x_{k+1} = A_k x_k + ... - x_{k+1}
// (Lagrangian cost + costate[k]' (A_k x_k + B_k u_k + c_k - x_{k+1})).
struct QpSolution {
  explicit QpSolution(int horizon);
  std::vector<QpStateVector> states;      // x_0 .. x_N
  std::vector<QpInputVector> inputs;      // u_0 .. u_{N-1}
  std::vector<QpStateVector> costates;    // k = 0 .. N-1, for the constraint producing x_{k+1}
  std::vector<QpInputVector> lower_multipliers, upper_multipliers;  // >= 0, zero where unbounded
};

struct QpSettings {
  int max_iterations = 50;
  double tolerance = 1e-10;  // on the max-norm of every residual and on the mean complementarity
  double initial_complementarity = 1.0;  // mu_0: initial multipliers lambda = mu_0 / s
  void validate() const;   // throws std::invalid_argument naming the field
};

struct QpResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;         // max-norm of stationarity, dynamics and bound residuals
  double complementarity = 0;  // mean lambda . s over bounded components
  bool factorization_failed = false;  // R_k + B_k' P B_k was not positive definite (solution invalid)
};

class RiccatiQpSolver {
 public:
  explicit RiccatiQpSolver(int horizon, const QpSettings& settings = {});
  ~RiccatiQpSolver();
  RiccatiQpSolver(RiccatiQpSolver&&) noexcept;
  RiccatiQpSolver& operator=(RiccatiQpSolver&&) noexcept;
  int horizon() const { return horizon_; }
  // Solves `problem` (its horizon must equal horizon()); writes the solution.
  QpResult solve(const QpProblem& problem, QpSolution& solution);

 private:
  struct StageWork;
  void compute_residuals(const QpProblem& problem, const QpSolution& s);
  bool factorize(const QpProblem& problem, const QpSolution& s);  // false: R_e not positive definite
  // Newton direction for the complementarity target sigma_mu (plus the affine-step
  // second-order term when corrector is set), into the step_* members.
  void solve_newton(const QpProblem& problem, const QpSolution& s, double sigma_mu, bool corrector);
  double max_step(const QpSolution& s) const;

  int horizon_;
  QpSettings settings_;
  std::vector<StageWork> work_;
  std::vector<QpStateMatrix> cost_to_go_;  // P_k, k = 1 .. N (index k)
  std::vector<QpStateVector> cost_to_go_gradient_;  // p_k
};

}  // namespace autotrans::nmpc
