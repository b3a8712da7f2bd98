#pragma once
// MINCO for s = 4 (Wang et al., "Geometrically constrained trajectory optimization for
// multicopters", T-RO 2022; AutoTrans Sec. IV-B): the minimum-snap spline of the payload
// position x_L [m] in the ENU world frame, as a function of its intermediate points and
// piece durations.
//
// The trajectory has M pieces p_i(t) = sum_j c_{i,j} t^j, j = 0..7, local time t in
// [0, T_i] [s]; coefficients per axis in ascending powers (trajectory-v1.md layout).
// Given the head and tail states (position, velocity, acceleration, jerk), the M - 1
// interior points q_i = p_i(T_i) and the durations T, the minimiser of
//   J = sum_i integral_0^{T_i} |p_i''''(t)|^2 dt
// is unique. Its optimality conditions make it C^6 at every junction (Euler-Lagrange of
// the snap energy: p^(8) = 0 on each piece, derivatives 0..2s-2 continuous), so the 8M
// coefficients solve the square linear system A(T) C = b(q, head, tail):
//   rows 0..3                      head: p_0^(k)(0) = head_k, k = 0..3
//   rows 4+8i .. 11+8i (junction i, between piece i and i+1), in this order:
//        p_i^(k)(T_i) - p_{i+1}^(k)(0) = 0  for k = 4, 5, 6
//        p_i(T_i) = q_i
//        p_i^(k)(T_i) - p_{i+1}^(k)(0) = 0  for k = 0, 1, 2, 3
//   rows 8M-4 .. 8M-1              tail: p_{M-1}^(k)(T_{M-1}) = tail_k
// A is banded (lower and upper bandwidth 8) and is factorised in O(M) by BandedLu.
//
// Gradients: for a cost K(C, T), with dK/dC and the explicit dK/dT given,
//   lambda = A^{-T} dK/dC,   dK/dq_i = lambda_{row of q_i},
//   dK/dT_i = dK/dT_i|explicit - sum_{rows r that involve T_i} lambda_r . p_i^(k_r + 1)(T_i)
// where k_r is the derivative order of row r (d/dT_i of p_i^(k)(T_i) = p_i^(k+1)(T_i));
// from A C = b: dC = -A^{-1} (dA) C for a change of T and dC = A^{-1} db for q.
//
// set_conditions() allocates; set_parameters(), the energy functions, propagate_gradient()
// and the samplers allocate nothing once the sizes are set.
#include <Eigen/Core>

#include "autotrans/planner/banded_lu.hpp"

namespace autotrans::planner {

// Columns: position [m], velocity [m/s], acceleration [m/s^2], jerk [m/s^3].
using BoundaryState = Eigen::Matrix<double, 3, 4>;
// Column k of the basis for derivative order r: d^r/dt^r t^k.
using PolynomialBasis = Eigen::Matrix<double, 8, 1>;

struct PieceTime {
  int piece;          // index of the piece containing the queried time
  double local_time;  // time since the start of that piece [s]
};

class Minco {
 public:
  static constexpr int kCoefficientsPerPiece = 8;  // degree 2s - 1 = 7

  // d^order/dt^order of (1, t, ..., t^7) at t; order 0..8 (zero from 8 on).
  static PolynomialBasis basis(int order, double t);
  // basis(r, t) for r = 0 .. orders - 1 into out[0 .. orders) (orders 1..8), from one
  // table of powers of t; bit for bit the same values as basis(r, t).
  static void bases(double t, int orders, PolynomialBasis* out);

  // pieces > 0 ("pieces"), head and tail finite ("head", "tail"); std::invalid_argument.
  void set_conditions(const BoundaryState& head, const BoundaryState& tail, int pieces);
  // points 3 x (M-1) [m] ("points"), durations size M, finite and > 0 [s] ("durations").
  // Solves for the coefficients; std::invalid_argument on bad input.
  void set_parameters(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations);

  int pieces() const { return pieces_; }
  // 8M x 3: rows 8i..8i+7 are piece i's coefficients of t^0..t^7, columns x, y, z.
  const Eigen::MatrixX3d& coefficients() const { return coefficients_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  const BoundaryState& head() const { return head_; }
  const BoundaryState& tail() const { return tail_; }
  double total_duration() const { return durations_.sum(); }

  // J = sum_i integral_0^{T_i} |snap|^2 dt [m^2/s^7], closed form (see minco.cpp).
  double energy() const;
  // Partial derivatives of J at fixed coefficients: dJ/dC (8M x 3) and dJ/dT (M),
  // dJ/dT_i = |p_i''''(T_i)|^2. Outputs are resized (no allocation if already sized).
  void energy_gradient_coefficients(Eigen::MatrixX3d& gradient) const;
  void energy_gradient_durations(Eigen::VectorXd& gradient) const;

  // Total derivatives of K(C(q, T), T) from its partials (see the header comment).
  // cost_by_durations may alias total_by_durations. Uses an internal workspace.
  void propagate_gradient(const Eigen::MatrixX3d& cost_by_coefficients,
                          const Eigen::VectorXd& cost_by_durations,
                          Eigen::Matrix3Xd& total_by_points,
                          Eigen::VectorXd& total_by_durations);

  // d^order p_i/dt^order at local time t of piece i (t is not clamped); order 0..8.
  Eigen::Vector3d derivative(int piece, double t, int order) const;
  Eigen::Vector3d position(int piece, double t) const { return derivative(piece, t, 0); }
  Eigen::Vector3d velocity(int piece, double t) const { return derivative(piece, t, 1); }
  Eigen::Vector3d acceleration(int piece, double t) const { return derivative(piece, t, 2); }
  Eigen::Vector3d jerk(int piece, double t) const { return derivative(piece, t, 3); }
  Eigen::Vector3d snap(int piece, double t) const { return derivative(piece, t, 4); }
  Eigen::Vector3d crackle(int piece, double t) const { return derivative(piece, t, 5); }

  // Piece and local time of global time t [s] since the start, clamped to [0, total].
  PieceTime locate(double t) const;

 private:
  void assemble();
  // Writes sign * basis(order, t) into row `row` of A at the columns of `piece`.
  void put_basis(int row, int piece, int order, double t, double sign);
  void check_piece(int piece) const;

  int pieces_ = 0;
  BoundaryState head_ = BoundaryState::Zero();
  BoundaryState tail_ = BoundaryState::Zero();
  Eigen::VectorXd durations_;
  Eigen::MatrixX3d coefficients_;  // b before the solve, C after
  Eigen::MatrixX3d adjoint_;       // lambda workspace
  BandedLu system_;
};

}  // namespace autotrans::planner
