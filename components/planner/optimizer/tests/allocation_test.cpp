// TrajectoryCost::operator() allocates nothing once set_boundary() has run: this
// executable compiles the cost, MINCO, flatness and L-BFGS sources with
// EIGEN_RUNTIME_NO_MALLOC and assertions on, so any Eigen heap allocation inside the
// forbidden window aborts the test. (The cost touches no other container there: the
// bubble list and MINCO's pivot vector are sized before.)
#include <gtest/gtest.h>

#include "optimizer_test_support.hpp"

namespace autotrans::planner {
namespace {

// Eigen's flag is one process-wide switch, so with threads = 2 it also covers the pieces
// the helper thread evaluates.
class TrajectoryCostAllocation : public ::testing::TestWithParam<int> {};

TEST_P(TrajectoryCostAllocation, CostAndGradientAllocateNothing) {
  const OptimizationSeed seed = test::random_seed(5, 11);
  const test::BallField field = test::balls_near_path(seed, 8, 11);
  TrajectoryCostParams params;
  params.threads = GetParam();
  params.limits.max_speed = 1.0;  // some penalties active
  TrajectoryCost cost(params, field);
  cost.set_boundary(seed.head, seed.tail, 5);
  Eigen::VectorXd x, gradient;
  cost.pack(seed.points, seed.durations, x);
  cost(x, gradient);  // sizes the gradient
  double sink = 0.0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 20; ++k) {
    x(k % x.size()) += 1e-3;
    sink += cost(x, gradient);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(sink, 0.0);
  EXPECT_GT(cost.breakdown().collision + cost.breakdown().feasibility, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Threads, TrajectoryCostAllocation, ::testing::Values(1, 2));

}  // namespace
}  // namespace autotrans::planner
