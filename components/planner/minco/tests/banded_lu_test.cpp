// BandedLu against Eigen's dense LU, including matrices that need row interchanges.
#include "autotrans/planner/banded_lu.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <stdexcept>

namespace autotrans::planner {
namespace {

struct Banded {
  BandedLu lu;
  Eigen::MatrixXd dense;
};

// Random band matrix; every third diagonal entry is zero so that pivoting is required.
Banded random_banded(int n, int lower, int upper, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Banded b;
  b.lu.resize(n, lower, upper);
  b.dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - lower); j <= std::min(n - 1, i + upper); ++j) {
      const double value = (i == j && i % 3 == 0) ? 0.0 : unit(rng);
      b.lu(i, j) = value;
      b.dense(i, j) = value;
    }
  }
  return b;
}

TEST(BandedLu, SolveMatchesDense) {
  for (const auto& [lower, upper] : {std::pair{3, 5}, std::pair{8, 8}, std::pair{0, 2}}) {
    Banded b = random_banded(48, lower, upper, 11u + lower);
    if (lower == 0) {  // an upper-triangular band needs nonzero diagonal entries
      for (int i = 0; i < 48; ++i) b.lu(i, i) = b.dense(i, i) = 2.0 + i % 3;
    }
    const Eigen::MatrixXd rhs = Eigen::MatrixXd::Random(48, 3);
    const Eigen::PartialPivLU<Eigen::MatrixXd> dense(b.dense);
    const Eigen::MatrixXd expected = dense.solve(rhs);
    const Eigen::MatrixXd expected_transposed = dense.transpose().solve(rhs);
    b.lu.factorize();
    Eigen::MatrixXd x = rhs, y = rhs;
    b.lu.solve(x);
    b.lu.solve_transposed(y);
    const double scale = expected.lpNorm<Eigen::Infinity>();
    EXPECT_LT((x - expected).lpNorm<Eigen::Infinity>(), 1e-11 * scale) << lower << upper;
    EXPECT_LT((y - expected_transposed).lpNorm<Eigen::Infinity>(),
              1e-11 * expected_transposed.lpNorm<Eigen::Infinity>());
    EXPECT_LT((b.dense * x - rhs).lpNorm<Eigen::Infinity>(), 1e-12 * scale * 10);
  }
}

TEST(BandedLu, SingularThrows) {
  BandedLu lu;
  lu.resize(4, 1, 1);
  lu(0, 0) = 1.0;
  lu(1, 1) = 1.0;
  lu(3, 3) = 1.0;  // column 2 entirely zero
  EXPECT_THROW(lu.factorize(), std::runtime_error);
  EXPECT_THROW(lu.resize(0, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
