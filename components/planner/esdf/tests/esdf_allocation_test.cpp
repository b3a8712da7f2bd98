// Counts global heap allocations (the executable links autotrans_heap_counter) to show
// that Esdf::rebuild reuses its storage: a rebuild
// of a region no larger than an earlier one allocates nothing (no fresh pages to fault in),
// while a fresh Esdf of the same region allocates its buffers.
#include <gtest/gtest.h>

#include "autotrans/testing/heap_counter.hpp"
#include "esdf_test_support.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

TEST(EsdfAllocation, RebuildOfANoLargerRegionAllocatesNothing) {
  const scenario::World world = testing::room_world(
      {scenario::AxisAlignedBox{Vector3d(1.0, 1.0, 0.0), Vector3d(2.2, 1.6, 2.4)},
       scenario::Cylinder{Eigen::Vector2d(4.0, 3.0), 0.4, 0.0, 2.5}});
  const WorldOccupancy solids(world);
  const EsdfParams params{0.1, 2.0};
  Esdf field(solids, Vector3d(0.0, 0.0, 0.0), Vector3d(6.0, 5.0, 3.0), params);

  long before = autotrans::testing::heap_allocations();
  field.rebuild(solids, Vector3d(0.0, 0.0, 0.0), Vector3d(6.0, 5.0, 3.0), params);  // the same region
  field.rebuild(solids, Vector3d(1.0, 1.0, 0.5), Vector3d(5.0, 4.0, 2.5), params);  // a smaller one
  const long rebuilds = autotrans::testing::heap_allocations() - before;
  OccupancyGrid grid;
  grid.reset(field.origin(), field.resolution(), field.size());
  solids.rasterize(grid);
  before = autotrans::testing::heap_allocations();
  field.rebuild(grid, params);
  const long grid_rebuild = autotrans::testing::heap_allocations() - before;
  EXPECT_EQ(rebuilds, 0);
  EXPECT_EQ(grid_rebuild, 0);

  // The counter sees a fresh build's buffers (so a zero above is not a dead counter).
  before = autotrans::testing::heap_allocations();
  const Esdf fresh(solids, Vector3d(1.0, 1.0, 0.5), Vector3d(5.0, 4.0, 2.5), params);
  EXPECT_GE(autotrans::testing::heap_allocations() - before, 4);
  EXPECT_EQ(fresh.voxel_value(3, 3, 3), field.voxel_value(3, 3, 3));
}

}  // namespace
}  // namespace autotrans::planner
