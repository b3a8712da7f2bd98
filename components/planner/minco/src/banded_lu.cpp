#include "autotrans/planner/banded_lu.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace autotrans::planner {

void BandedLu::resize(int n, int lower, int upper) {
  if (n <= 0 || lower < 0 || upper < 0) {
    throw std::invalid_argument("BandedLu::resize needs n > 0 and bandwidths >= 0");
  }
  n_ = n;
  lower_ = lower;
  upper_ = upper;
  stride_ = static_cast<std::size_t>(2 * lower + upper + 1);
  data_.assign(static_cast<std::size_t>(n) * stride_, 0.0);
  pivots_.assign(static_cast<std::size_t>(n), 0);
}

void BandedLu::set_zero() { std::fill(data_.begin(), data_.end(), 0.0); }

void BandedLu::factorize() {
  const int width = lower_ + upper_;  // U's upper bandwidth after interchanges
  for (int k = 0; k < n_; ++k) {
    const int last_row = std::min(n_ - 1, k + lower_);
    const int count = std::min(n_ - 1, k + width) - k;  // columns k+1 .. k+count
    int pivot = k;
    for (int i = k + 1; i <= last_row; ++i) {
      if (std::abs((*this)(i, k)) > std::abs((*this)(pivot, k))) pivot = i;
    }
    pivots_[static_cast<std::size_t>(k)] = pivot;
    const double diagonal = (*this)(pivot, k);
    if (diagonal == 0.0 || !std::isfinite(diagonal)) {
      throw std::runtime_error("BandedLu::factorize: singular at column " + std::to_string(k));
    }
    double* pivot_row = &data_[index(k, k)];
    if (pivot != k) std::swap_ranges(pivot_row, pivot_row + count + 1, &data_[index(pivot, k)]);
    for (int i = k + 1; i <= last_row; ++i) {
      double* row = &data_[index(i, k)];
      const double multiplier = row[0] / diagonal;
      row[0] = multiplier;  // L below the diagonal, in elimination order
      if (multiplier == 0.0) continue;
      for (int j = 1; j <= count; ++j) row[j] -= multiplier * pivot_row[j];
    }
  }
}

namespace {

// Read-only view of the factors for the substitution templates below.
struct FactorView {
  int n, lower, upper;
  std::size_t stride;
  const double* __restrict data;  // the factors; no right-hand column overlaps them
  const int* pivots;
  const double* row(int k) const { return data + static_cast<std::size_t>(k) * stride + lower; }
  double at(int i, int k) const { return row(i)[k - i]; }
};

// A = P_0 L_0 P_1 L_1 ... P_{n-1} L_{n-1} U with P_k the interchange of rows k and
// pivots[k] and L_k the unit elimination of column k. C right-hand columns (pointers to
// contiguous columns) are solved at once: they are independent, so interleaving them hides
// the latency of each column's serial recurrence.
template <int C>
void solve_columns(const FactorView& lu, double* const* columns) {
  const int width = lu.lower + lu.upper;
  // The columns never alias each other or the factors (FactorView::data); saying so lets
  // the compiler keep x[c][k] in a register across the row updates (the same operations,
  // the same bits).
  double* __restrict x[C];
  for (int c = 0; c < C; ++c) x[c] = columns[c];
  for (int k = 0; k < lu.n; ++k) {  // y = L^{-1} P^T b, replaying the elimination
    const int pivot = lu.pivots[k];
    double xk[C];
    for (int c = 0; c < C; ++c) {
      xk[c] = x[c][pivot];
      x[c][pivot] = x[c][k];
      x[c][k] = xk[c];
    }
    const int last = std::min(lu.n - 1, k + lu.lower);
    for (int i = k + 1; i <= last; ++i) {
      const double l = lu.at(i, k);
      for (int c = 0; c < C; ++c) x[c][i] -= l * xk[c];
    }
  }
  for (int k = lu.n - 1; k >= 0; --k) {  // x = U^{-1} y
    const double* row = lu.row(k);
    double sum[C];
    for (int c = 0; c < C; ++c) sum[c] = x[c][k];
    const int last = std::min(lu.n - 1 - k, width);
    for (int j = 1; j <= last; ++j) {
      for (int c = 0; c < C; ++c) sum[c] -= row[j] * x[c][k + j];
    }
    for (int c = 0; c < C; ++c) x[c][k] = sum[c] / row[0];
  }
}

// A^T = U^T L_{n-1}^T P_{n-1} ... L_0^T P_0: solve U^T w = g, then apply P_k L_k^{-T} for
// k = n-1 down to 0.
template <int C>
void solve_transposed_columns(const FactorView& lu, double* const* columns) {
  const int width = lu.lower + lu.upper;
  double* __restrict x[C];  // as in solve_columns
  for (int c = 0; c < C; ++c) x[c] = columns[c];
  for (int k = 0; k < lu.n; ++k) {  // U^T w = g, column-oriented: row k of U is contiguous
    const double* row = lu.row(k);
    double xk[C];
    for (int c = 0; c < C; ++c) x[c][k] = xk[c] = x[c][k] / row[0];
    const int last = std::min(lu.n - 1 - k, width);
    for (int j = 1; j <= last; ++j) {
      for (int c = 0; c < C; ++c) x[c][k + j] -= row[j] * xk[c];
    }
  }
  for (int k = lu.n - 1; k >= 0; --k) {
    double sum[C];
    for (int c = 0; c < C; ++c) sum[c] = x[c][k];
    const int last = std::min(lu.n - 1, k + lu.lower);
    for (int i = k + 1; i <= last; ++i) {
      const double l = lu.at(i, k);
      for (int c = 0; c < C; ++c) sum[c] -= l * x[c][i];
    }
    const int pivot = lu.pivots[k];
    for (int c = 0; c < C; ++c) {
      x[c][k] = x[c][pivot];
      x[c][pivot] = sum[c];
    }
  }
}

// Calls solve(std::integral_constant<int, C>, columns) for groups of three columns (the
// x, y, z of MINCO), then for the remaining columns one by one.
template <class Solve>
void by_column_groups(Eigen::Ref<Eigen::MatrixXd> rhs, Solve&& solve) {
  Eigen::Index c = 0;
  for (; c + 3 <= rhs.cols(); c += 3) {
    double* const x[3] = {rhs.col(c).data(), rhs.col(c + 1).data(), rhs.col(c + 2).data()};
    solve(std::integral_constant<int, 3>{}, x);
  }
  for (; c < rhs.cols(); ++c) {
    double* const x[1] = {rhs.col(c).data()};
    solve(std::integral_constant<int, 1>{}, x);
  }
}

}  // namespace

void BandedLu::solve(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  const FactorView lu{n_, lower_, upper_, stride_, data_.data(), pivots_.data()};
  by_column_groups(rhs, [&](auto columns, double* const* x) {
    solve_columns<decltype(columns)::value>(lu, x);
  });
}

void BandedLu::solve_transposed(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  const FactorView lu{n_, lower_, upper_, stride_, data_.data(), pivots_.data()};
  by_column_groups(rhs, [&](auto columns, double* const* x) {
    solve_transposed_columns<decltype(columns)::value>(lu, x);
  });
}

}  // namespace autotrans::planner
