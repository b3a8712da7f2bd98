// The inner functions (forward, backward, penalty evaluation) allocate nothing:
// global operator new is replaced in this test executable to count calls while a
// window is open.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/penalties.hpp"
#include "random_trajectory.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load()) allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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

  allocations = 0;
  counting = true;
  for (int i = 0; i < 100; ++i) {
    sink += map.forward(d).collective_thrust;
    map.backward(d, upstream, gradient);
    sink += penalty.evaluate(d, gv, ga, gj, gs);
    sink += map.cable_point_jacobian(d.acceleration, 0.5).trace();
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(sink, 0.0);
  // The counter works: a heap allocation inside the window is seen.
  counting = true;
  auto* probe = new double(1.0);
  counting = false;
  delete probe;
  EXPECT_EQ(allocations.load(), 1);
}

}  // namespace
}  // namespace autotrans::planner
