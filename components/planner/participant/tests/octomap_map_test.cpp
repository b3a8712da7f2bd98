// OctoMap blobs (full and incremental) to an occupancy grid.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "autotrans/planner/octomap_map.hpp"

namespace autotrans::planner {
namespace {

// Occupied voxels whose centre lies inside [lo, hi].
int occupied_inside(const OccupancyGrid& grid, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  int count = 0;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        const Eigen::Vector3d c = grid.voxel_center(i, j, k);
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all() && grid.occupied[grid.index(i, j, k)])
          ++count;
      }
  return count;
}

// Leaves of 0.1 m filling x in [1, 1.5], y in [-0.5, 0.5], z in [0, 2]: 5 x 10 x 20.
octomap::OcTree block() {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 20; ++k)
        tree.updateNode(octomap::point3d(1.05f + 0.1f * i, -0.45f + 0.1f * j, 0.05f + 0.1f * k), true);
  return tree;
}

const Eigen::Vector3d kLo(-2, -2, 0), kHi(2, 2, 3);

TEST(OctomapMap, FullMapOccupiesExactlyTheLeafVoxelsAndTheWalls) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0));
  EXPECT_EQ(map.version(), 1u);
  OccupancyGrid grid;
  map.rasterize(kLo, kHi, 0.1, grid);
  EXPECT_EQ(occupied_inside(grid, kLo, kHi), 1000);
  EXPECT_TRUE(grid.occupied[grid.index(0, 0, 0)]);  // below and beside the region: wall
  const Eigen::Vector3i inside = ((Eigen::Vector3d(1.25, 0.05, 1.05) - grid.origin) / 0.1).cast<int>();
  EXPECT_TRUE(grid.occupied[grid.index(inside.x(), inside.y(), inside.z())]);
}

TEST(OctomapMap, IncrementalUpdateNeedsItsBaseVersion) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0));
  octomap::OcTree change(0.1);
  change.updateNode(octomap::point3d(-1.05f, 0.05f, 1.05f), true);   // a new occupied leaf
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);  // a block leaf becomes free
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);
  const auto wrong = map.apply(octomap_blob(change), false, 3, 2);
  ASSERT_TRUE(wrong);
  EXPECT_NE(wrong->find("applies to version 2, the planner holds 1"), std::string::npos) << *wrong;
  ASSERT_FALSE(map.apply(octomap_blob(change), false, 2, 1));
  EXPECT_EQ(map.version(), 2u);
  OccupancyGrid grid;
  map.rasterize(kLo, kHi, 0.1, grid);
  EXPECT_EQ(occupied_inside(grid, kLo, kHi), 1000);  // one added, one freed
  EXPECT_EQ(map.occupied_leaves() >= 1u, true);
  const Eigen::Vector3i added = ((Eigen::Vector3d(-1.05, 0.05, 1.05) - grid.origin) / 0.1).cast<int>();
  EXPECT_TRUE(grid.occupied[grid.index(added.x(), added.y(), added.z())]);
  const Eigen::Vector3i freed = ((Eigen::Vector3d(1.05, -0.45, 0.05) - grid.origin) / 0.1).cast<int>();
  EXPECT_FALSE(grid.occupied[grid.index(freed.x(), freed.y(), freed.z())]);
}

TEST(OctomapMap, UnreadableBlobIsRefusedAndLeavesTheMap) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0));
  const auto error = map.apply({1, 2, 3, 4}, true, 2, 0);
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("cannot be read"), std::string::npos);
  EXPECT_EQ(map.version(), 1u);
}

}  // namespace
}  // namespace autotrans::planner
