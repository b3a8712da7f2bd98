// The inner functions (forward, backward, penalty evaluation) allocate nothing: the
// executable links the counting operator new (autotrans/testing/heap_counter.hpp).
#include <gtest/gtest.h>

#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/penalties.hpp"
#include "autotrans/testing/heap_counter.hpp"
#include "random_trajectory.hpp"

namespace autotrans::planner {
namespace {

TEST(FlatnessAllocation, InnerFunctionsAllocateNothing) {
  const FlatnessMap map(SystemParams{});
  const FeasibilityPenalty penalty(SystemParams{}, FeasibilityLimits{}, FeasibilityWeights{});
  const PayloadDerivatives d = testing::RandomTrajectory(5, 6.0).sample(0.5);  // violates limits
  FlatStateGradient upstream;
  upstream.thrust_vector = Eigen::Vector3d(0.1, 0.2, 0.3);
  upstream.quadrotor_position = Eigen::Vector3d(1.0, 0.0, 0.0);
  PayloadGradient gradient;
  Eigen::Vector3d gv = Eigen::Vector3d::Zero(), ga = gv, gj = gv, gs = gv;
  double sink = 0.0;

  const long before = autotrans::testing::heap_allocations();
  for (int i = 0; i < 100; ++i) {
    sink += map.forward(d).collective_thrust;
    map.backward(d, upstream, gradient);
    sink += penalty.evaluate(d, gv, ga, gj, gs);
    sink += map.cable_point_jacobian(d.acceleration, 0.5).trace();
  }
  EXPECT_EQ(autotrans::testing::heap_allocations() - before, 0);
  EXPECT_GT(sink, 0.0);
  // The counter works: a heap allocation is seen.
  const long probe_before = autotrans::testing::heap_allocations();
  double* volatile probe = new double(1.0);  // volatile: the allocation cannot be elided
  const long probe_count = autotrans::testing::heap_allocations() - probe_before;
  delete probe;
  EXPECT_EQ(probe_count, 1);
}

}  // namespace
}  // namespace autotrans::planner
