#include "autotrans/planner/banded_lu.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
    const int last_col = std::min(n_ - 1, k + width);
    int pivot = k;
    for (int i = k + 1; i <= last_row; ++i) {
      if (std::abs((*this)(i, k)) > std::abs((*this)(pivot, k))) pivot = i;
    }
    pivots_[static_cast<std::size_t>(k)] = pivot;
    const double diagonal = (*this)(pivot, k);
    if (diagonal == 0.0 || !std::isfinite(diagonal)) {
      throw std::runtime_error("BandedLu::factorize: singular at column " + std::to_string(k));
    }
    if (pivot != k) {
      for (int j = k; j <= last_col; ++j) std::swap((*this)(k, j), (*this)(pivot, j));
    }
    for (int i = k + 1; i <= last_row; ++i) {
      const double multiplier = (*this)(i, k) / diagonal;
      (*this)(i, k) = multiplier;  // L below the diagonal, in elimination order
      if (multiplier == 0.0) continue;
      for (int j = k + 1; j <= last_col; ++j) (*this)(i, j) -= multiplier * (*this)(k, j);
    }
  }
}

// A = P_0 L_0 P_1 L_1 ... P_{n-1} L_{n-1} U with P_k the interchange of rows k and
// pivots_[k] and L_k the unit elimination of column k.
void BandedLu::solve(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  const int width = lower_ + upper_;
  for (int k = 0; k < n_; ++k) {  // y = L^{-1} P^T b, replaying the elimination
    const int pivot = pivots_[static_cast<std::size_t>(k)];
    if (pivot != k) rhs.row(k).swap(rhs.row(pivot));
    for (int i = k + 1; i <= std::min(n_ - 1, k + lower_); ++i) {
      rhs.row(i) -= (*this)(i, k) * rhs.row(k);
    }
  }
  for (int k = n_ - 1; k >= 0; --k) {  // x = U^{-1} y
    for (int j = k + 1; j <= std::min(n_ - 1, k + width); ++j) {
      rhs.row(k) -= (*this)(k, j) * rhs.row(j);
    }
    rhs.row(k) /= (*this)(k, k);
  }
}

// A^T = U^T L_{n-1}^T P_{n-1} ... L_0^T P_0: solve U^T w = g, then apply
// (P_0 L_0^{-T}) ... (P_{n-1} L_{n-1}^{-T}) from the right-most factor inwards.
void BandedLu::solve_transposed(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  const int width = lower_ + upper_;
  for (int k = 0; k < n_; ++k) {  // U^T w = g
    for (int i = std::max(0, k - width); i < k; ++i) rhs.row(k) -= (*this)(i, k) * rhs.row(i);
    rhs.row(k) /= (*this)(k, k);
  }
  for (int k = n_ - 1; k >= 0; --k) {
    for (int i = k + 1; i <= std::min(n_ - 1, k + lower_); ++i) {
      rhs.row(k) -= (*this)(i, k) * rhs.row(i);
    }
    const int pivot = pivots_[static_cast<std::size_t>(k)];
    if (pivot != k) rhs.row(k).swap(rhs.row(pivot));
  }
}

}  // namespace autotrans::planner
