#include "autotrans/planner/minco.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace autotrans::planner {
namespace {

constexpr int kN = Minco::kCoefficientsPerPiece;
constexpr int kBandwidth = 8;  // lower and upper, for the row order in minco.hpp
// Derivative order of each row of a junction block (offset 3 is the point row, order 0).
constexpr int kJunctionOrder[kN] = {4, 5, 6, 0, 0, 1, 2, 3};

// kFalling[r][j] = j! / (j - r)!, the coefficient of t^(j - r) in d^r/dt^r t^j (exact
// integers; a table, because basis() runs for every quadrature sample and order).
constexpr auto kFalling = [] {
  std::array<std::array<double, kN>, kN> table{};
  for (int order = 0; order < kN; ++order) {
    for (int j = order; j < kN; ++j) {
      double product = 1.0;
      for (int k = j - order + 1; k <= j; ++k) product *= k;
      table[order][j] = product;
    }
  }
  return table;
}();
constexpr int kPointRow = 3;
constexpr double kFactorial[7] = {1.0, 1.0, 2.0, 6.0, 24.0, 120.0, 720.0};

[[noreturn]] void reject(const std::string& argument, const std::string& rule) {
  throw std::invalid_argument("Minco: " + argument + " " + rule);
}

std::string shape(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

// Snap Gram matrix of one piece: G(a, b) = integral_0^T (d^4 t^{a+4}/dt^4)(d^4 t^{b+4}/dt^4)
// dt = f_a f_b T^{a+b+1} / (a+b+1) with f_a = (a+4)!/a! = 24, 120, 360, 840, so that the
// piece's snap energy is trace(C_hi^T G C_hi) for C_hi its coefficients of t^4..t^7.
Eigen::Matrix4d snap_gram(double duration) {
  constexpr double falling[4] = {24.0, 120.0, 360.0, 840.0};
  double powers[8];
  powers[0] = duration;
  for (int e = 1; e < 8; ++e) powers[e] = powers[e - 1] * duration;
  Eigen::Matrix4d gram;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      gram(a, b) = falling[a] * falling[b] * powers[a + b] / double(a + b + 1);
    }
  }
  return gram;
}

}  // namespace

PolynomialBasis Minco::basis(int order, double t) {
  PolynomialBasis values = PolynomialBasis::Zero();
  double power = 1.0;  // t^(j - order)
  for (int j = order; j < kN; ++j) {
    values(j) = kFalling[order][j] * power;
    power *= t;
  }
  return values;
}

void Minco::bases(double t, int orders, PolynomialBasis* out) {
  double powers[kN];  // t^k by repeated products, the same rounding as basis()
  powers[0] = 1.0;
  for (int k = 1; k < kN; ++k) powers[k] = powers[k - 1] * t;
  for (int order = 0; order < orders; ++order) {
    PolynomialBasis& values = out[order];
    for (int j = 0; j < order; ++j) values(j) = 0.0;
    for (int j = order; j < kN; ++j) values(j) = kFalling[order][j] * powers[j - order];
  }
}

void Minco::set_conditions(const BoundaryState& head, const BoundaryState& tail, int pieces) {
  if (pieces <= 0) reject("pieces", "must be > 0 (got " + std::to_string(pieces) + ")");
  if (!head.allFinite()) reject("head", "must be finite");
  if (!tail.allFinite()) reject("tail", "must be finite");
  head_ = head;
  tail_ = tail;
  if (pieces != pieces_) {
    pieces_ = pieces;
    durations_.setZero(pieces);
    coefficients_.setZero(kN * pieces, 3);
    adjoint_.setZero(kN * pieces, 3);
    system_.resize(kN * pieces, kBandwidth, kBandwidth);
  }
}

void Minco::put_basis(int row, int piece, int order, double t, double sign) {
  const PolynomialBasis values = basis(order, t);
  for (int j = order; j < kN; ++j) system_(row, kN * piece + j) = sign * values(j);
}

void Minco::set_parameters(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations) {
  if (pieces_ == 0) reject("pieces", "unset: call set_conditions first");
  if (points.cols() != pieces_ - 1) {
    reject("points", "must be " + shape(3, pieces_ - 1) + " (got " +
                         shape(points.rows(), points.cols()) + ")");
  }
  if (!points.allFinite()) reject("points", "must be finite");
  if (durations.size() != pieces_) {
    reject("durations", "must have size " + std::to_string(pieces_) + " (got " +
                            std::to_string(durations.size()) + ")");
  }
  if (!durations.allFinite() || !(durations.array() > 0.0).all()) {
    reject("durations", "must be finite and > 0");
  }
  durations_ = durations;

  system_.set_zero();
  coefficients_.setZero();  // right-hand side b
  for (int k = 0; k < 4; ++k) {  // head: p_0^(k)(0) = k! c_{0,k}
    system_(k, k) = kFactorial[k];
    coefficients_.row(k) = head_.col(k).transpose();
  }
  for (int i = 0; i + 1 < pieces_; ++i) {
    const int first_row = 4 + kN * i;
    for (int offset = 0; offset < kN; ++offset) {
      const int order = kJunctionOrder[offset];
      put_basis(first_row + offset, i, order, durations_(i), 1.0);
      if (offset == kPointRow) continue;
      // -p_{i+1}^(k)(0) = -k! c_{i+1,k}
      system_(first_row + offset, kN * (i + 1) + order) = -kFactorial[order];
    }
    coefficients_.row(first_row + kPointRow) = points.col(i).transpose();
  }
  const int last = pieces_ - 1;
  for (int k = 0; k < 4; ++k) {
    put_basis(kN * pieces_ - 4 + k, last, k, durations_(last), 1.0);
    coefficients_.row(kN * pieces_ - 4 + k) = tail_.col(k).transpose();
  }
  system_.factorize();
  system_.solve(coefficients_);
}

// J_i = sum_{a,b} G(a, b) c_{i,a+4} . c_{i,b+4} (snap_gram); dJ/dC_hi = 2 G C_hi.
double Minco::energy() const {
  double total = 0.0;
  for (int i = 0; i < pieces_; ++i) {
    const auto high = coefficients_.middleRows<4>(kN * i + 4);
    total += (high.transpose() * snap_gram(durations_(i)) * high).trace();
  }
  return total;
}

void Minco::energy_gradient_coefficients(Eigen::MatrixX3d& gradient) const {
  gradient.resize(kN * pieces_, 3);
  for (int i = 0; i < pieces_; ++i) {
    gradient.middleRows<4>(kN * i).setZero();
    gradient.middleRows<4>(kN * i + 4).noalias() =
        2.0 * snap_gram(durations_(i)) * coefficients_.middleRows<4>(kN * i + 4);
  }
}

// d/dT integral_0^T |snap|^2 dt = |snap(T)|^2 at fixed coefficients.
void Minco::energy_gradient_durations(Eigen::VectorXd& gradient) const {
  gradient.resize(pieces_);
  for (int i = 0; i < pieces_; ++i) gradient(i) = snap(i, durations_(i)).squaredNorm();
}

void Minco::propagate_gradient(const Eigen::MatrixX3d& cost_by_coefficients,
                               const Eigen::VectorXd& cost_by_durations,
                               Eigen::Matrix3Xd& total_by_points,
                               Eigen::VectorXd& total_by_durations) {
  if (cost_by_coefficients.rows() != kN * pieces_) {
    reject("cost_by_coefficients", "must be " + shape(kN * pieces_, 3));
  }
  if (cost_by_durations.size() != pieces_) {
    reject("cost_by_durations", "must have size " + std::to_string(pieces_));
  }
  adjoint_ = cost_by_coefficients;
  system_.solve_transposed(adjoint_);  // lambda = A^{-T} dK/dC
  total_by_durations = cost_by_durations;
  total_by_points.resize(3, pieces_ - 1);
  // A row of order k touching piece i contributes d/dT_i [p_i^(k)(T_i)] = p_i^(k+1)(T_i).
  const auto subtract_rows = [&](int first_row, int piece, const int* orders, int rows) {
    for (int r = 0; r < rows; ++r) {
      total_by_durations(piece) -= adjoint_.row(first_row + r).dot(
          derivative(piece, durations_(piece), orders[r] + 1).transpose());
    }
  };
  for (int i = 0; i + 1 < pieces_; ++i) {
    const int first_row = 4 + kN * i;
    total_by_points.col(i) = adjoint_.row(first_row + kPointRow).transpose();
    subtract_rows(first_row, i, kJunctionOrder, kN);
  }
  constexpr int kTailOrder[4] = {0, 1, 2, 3};
  subtract_rows(kN * pieces_ - 4, pieces_ - 1, kTailOrder, 4);
}

void Minco::check_piece(int piece) const {
  if (piece < 0 || piece >= pieces_) {
    throw std::out_of_range("Minco: piece " + std::to_string(piece) + " not in [0, " +
                            std::to_string(pieces_) + ")");
  }
}

Eigen::Vector3d Minco::derivative(int piece, double t, int order) const {
  check_piece(piece);
  if (order < 0 || order > kN) throw std::out_of_range("Minco: derivative order not in 0..8");
  if (order == kN) return Eigen::Vector3d::Zero();
  return coefficients_.middleRows<kN>(kN * piece).transpose() * basis(order, t);
}

PieceTime Minco::locate(double t) const {
  check_piece(0);
  double local = std::max(t, 0.0);
  for (int i = 0; i + 1 < pieces_; ++i) {
    if (local <= durations_(i)) return {i, local};
    local -= durations_(i);
  }
  return {pieces_ - 1, std::min(local, durations_(pieces_ - 1))};
}

}  // namespace autotrans::planner
