// Counts global heap allocations to show that a repeated search reuses its pools: the
// expansion loop itself allocates nothing once the node pool, open list and cell table have
// grown, so a second identical search allocates only its output (message, path segments).
#include <gtest/gtest.h>

#include "analytic_fields.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/testing/heap_counter.hpp"

namespace autotrans::planner {
namespace {

TEST(KinodynamicAstarAllocation, RepeatedSearchAllocatesOnlyItsOutput) {
  KinodynamicAstarParams p;
  p.bounds_min = {-1.0, -3.0, 0.3};
  p.bounds_max = {11.0, 3.0, 3.0};
  test::AnalyticField field;
  field.add_box({-20, -20, -1}, {20, 20, 0});
  field.add_box({3, -1.5, 0}, {3.6, 0.4, 4}).add_box({6, -0.2, 0}, {6.5, 2.5, 4});
  KinodynamicAstar planner(p);
  const Eigen::Vector3d start(0, 0, 1), goal(10, 0.5, 1.4);
  const KinodynamicAstarResult warm = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  ASSERT_TRUE(warm.ok()) << warm.message;
  ASSERT_GE(warm.expansions, 20);
  const long before = autotrans::testing::heap_allocations();
  const KinodynamicAstarResult again = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  const long allocations = autotrans::testing::heap_allocations() - before;
  ASSERT_TRUE(again.ok());
  // Output only: the path's segment vector grows by doubling (log2 of its size + 1 times)
  // plus the reversal-free build; far fewer than one allocation per expansion.
  std::printf("%d expansions, %zu segments, %ld allocations\n", again.expansions,
              again.path.segments.size(), allocations);
  EXPECT_LE(allocations, 12);
}

}  // namespace
}  // namespace autotrans::planner
