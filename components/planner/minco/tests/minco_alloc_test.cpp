// No heap allocation in set_parameters, the energy functions, propagate_gradient and the
// samplers once set_conditions has sized everything. Built with EIGEN_RUNTIME_NO_MALLOC and
// assertions on (see CMakeLists.txt), so an Eigen allocation aborts the test; BandedLu's
// std::vector storage is only resized by set_conditions.
#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/planner/minco.hpp"
#include "minco_fixture.hpp"

namespace autotrans::planner {
namespace {

TEST(MincoAllocation, GuardIsLive) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixX3d m(10, 3);
        m.setZero();
      },
      "");
}

TEST(MincoAllocation, EvaluationAllocatesNothing) {
  const test::Problem p = test::random_problem(7, 5u);
  Minco minco;
  minco.set_conditions(p.head, p.tail, 7);
  Eigen::MatrixX3d by_coefficients(56, 3);
  Eigen::VectorXd by_durations(7), total_by_durations(7);
  Eigen::Matrix3Xd by_points(3, 6);
  Eigen::VectorXd durations = p.durations;
  double checksum = 0.0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int round = 0; round < 3; ++round) {
    durations(round) *= 1.1;
    minco.set_parameters(p.points, durations);
    checksum += minco.energy();
    minco.energy_gradient_coefficients(by_coefficients);
    minco.energy_gradient_durations(by_durations);
    minco.propagate_gradient(by_coefficients, by_durations, by_points, total_by_durations);
    const PieceTime at = minco.locate(0.5 * minco.total_duration());
    checksum += minco.position(at.piece, at.local_time).sum() + minco.crackle(2, 0.1).sum();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_TRUE(std::isfinite(checksum));
  EXPECT_GT(total_by_durations.norm(), 0.0);
}

}  // namespace
}  // namespace autotrans::planner
