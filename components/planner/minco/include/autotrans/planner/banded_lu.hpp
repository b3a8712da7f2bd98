#pragma once
// LU factorisation with partial (row) pivoting of a square banded matrix, O(n p (p + q))
// time and O(n (2p + q)) memory for lower bandwidth p and upper bandwidth q (the scheme of
// LAPACK dgbtrf, written from the algorithm: row interchanges stay inside the band but
// widen U's upper bandwidth to p + q).
//
// Pivoting is used because MINCO's constraint matrix has zero diagonal entries for some
// row orders and no ordering is known to make every leading minor nonzero for every T;
// the extra cost over unpivoted elimination is about 2x and the scaling stays linear.
#include <Eigen/Core>

#include <cassert>
#include <vector>

namespace autotrans::planner {

class BandedLu {
 public:
  // Allocates and zeroes an n x n matrix with the given bandwidths (all >= 0, n > 0).
  void resize(int n, int lower, int upper);
  void set_zero();
  int size() const { return n_; }

  // Entry (row, col) before factorisation; requires -upper <= row - col <= lower.
  double& operator()(int row, int col) {
    assert(row - col <= lower_ && col - row <= upper_ + lower_);
    return data_[index(row, col)];
  }
  double operator()(int row, int col) const { return data_[index(row, col)]; }

  // Overwrites the stored matrix by its factors; throws std::runtime_error if singular.
  void factorize();
  // In place: rhs <- A^{-1} rhs and rhs <- A^{-T} rhs (rhs has n rows, any columns).
  void solve(Eigen::Ref<Eigen::MatrixXd> rhs) const;
  void solve_transposed(Eigen::Ref<Eigen::MatrixXd> rhs) const;

 private:
  // Row-major band: row i keeps columns i - lower .. i + lower + upper contiguously, so the
  // elimination's row updates and the back substitution run over contiguous memory.
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * stride_ +
           static_cast<std::size_t>(col - row + lower_);
  }

  int n_ = 0, lower_ = 0, upper_ = 0;
  std::size_t stride_ = 0;  // 2 lower + upper + 1 stored entries per row
  std::vector<double> data_;
  std::vector<int> pivots_;
};

}  // namespace autotrans::planner
