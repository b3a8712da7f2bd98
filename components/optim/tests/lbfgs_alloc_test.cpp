// No heap allocation inside Lbfgs::minimize after construction. This file and lbfgs.cpp are
// compiled with EIGEN_RUNTIME_NO_MALLOC and assertions on, so any Eigen allocation while
// malloc is forbidden aborts the test.
#include <gtest/gtest.h>

#include "autotrans/optim/lbfgs.hpp"
#include "test_functions.hpp"

namespace autotrans::optim {
namespace {

TEST(LbfgsAllocation, GuardIsLive) {
  // The guard must really abort, or the test below proves nothing.
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(100);
        v.setZero();
      },
      "");
}

TEST(LbfgsAllocation, MinimizeAllocatesNothing) {
  Lbfgs solver(50);
  Eigen::VectorXd x(50);
  for (int i = 0; i < 50; ++i) x(i) = i % 2 == 0 ? -1.2 : 1.0;
  Eigen::internal::set_is_malloc_allowed(false);
  const LbfgsResult first = solver.minimize(test::Rosenbrock{}, x);
  const LbfgsResult second = solver.minimize(test::Rosenbrock{}, x);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(first.status, LbfgsStatus::kConverged);
  EXPECT_EQ(second.status, LbfgsStatus::kConverged);
  EXPECT_GT(first.iterations, 20);
}

}  // namespace
}  // namespace autotrans::optim
