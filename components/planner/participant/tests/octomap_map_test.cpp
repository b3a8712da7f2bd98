// OctoMap blobs (full and incremental) to an occupancy grid, and the planner participant's
// local field over them (map_region, MapField).
#include <gtest/gtest.h>

#include <chrono>

#include "autotrans/runtime/validation.hpp"
#include <octomap/OcTree.h>

#include <cmath>
#include <stdexcept>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/map_field.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/replan.hpp"

namespace autotrans::planner {
namespace {

// The hanging system of a 0.5 m cable with a 0.2 m quadrotor sphere: m above the payload.
constexpr double kHanging = 0.7;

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
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0, 0.1));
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
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0, 0.1));
  octomap::OcTree change(0.1);
  change.updateNode(octomap::point3d(-1.05f, 0.05f, 1.05f), true);   // a new occupied leaf
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);  // a block leaf becomes free
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);
  change.updateNode(octomap::point3d(1.05f, -0.45f, 0.05f), false);
  const auto wrong = map.apply(octomap_blob(change), false, 3, 2, 0.1);
  ASSERT_TRUE(wrong);
  EXPECT_NE(wrong->find("applies to version 2, the planner holds 1"), std::string::npos) << *wrong;
  ASSERT_FALSE(map.apply(octomap_blob(change), false, 2, 1, 0.1));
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

// The hostile incremental update of issue 20: 61 bytes whose root is one leaf, which
// covers 65536^3 finest voxels. Refused after counting the voxels inside the planning
// bounds (here 4 x 4 x 3 m at 0.1 m: 48,000, under the limit, so it applies), or in
// milliseconds when even those are above the limit; the map keeps its version either way.
TEST(OctomapMap, AnUpdateCoveringTheWholeTreeIsBoundedByTheRegion) {
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
  std::vector<std::uint8_t> root_leaf(header.begin(), header.end());
  root_leaf.push_back(0);
  root_leaf.push_back(0);
  ASSERT_EQ(root_leaf.size(), 61u);

  MapUpdateLimits limits;
  limits.region = {kLo, kHi};
  OctomapMap bounded(limits);
  ASSERT_FALSE(bounded.apply(octomap_blob(block()), true, 1, 0, 0.1));
  const auto start = std::chrono::steady_clock::now();
  const auto applied = bounded.apply(root_leaf, false, 2, 1, 0.1);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_FALSE(applied) << *applied;
  EXPECT_EQ(bounded.version(), 2u);
  EXPECT_LT(seconds, 30.0);  // unbounded, it would not end; bounded, about 0.1 s here

  limits.max_changed_voxels = 10000;  // below the region's 48,000 voxels
  OctomapMap strict(limits);
  ASSERT_FALSE(strict.apply(octomap_blob(block()), true, 1, 0, 0.1));
  const auto refused = strict.apply(root_leaf, false, 2, 1, 0.1);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("changes more than 10000 voxels inside the planning bounds"), std::string::npos) << *refused;
  EXPECT_EQ(strict.version(), 1u);
  OccupancyGrid grid;
  strict.rasterize(kLo, kHi, 0.1, grid);
  EXPECT_EQ(occupied_inside(grid, kLo, kHi), 1000);  // the block, unchanged
}

// The blob's resolution must be the message's, for full and incremental updates alike.
TEST(OctomapMap, ResolutionOtherThanTheMessagesIsRefused) {
  OctomapMap map;
  const auto full = map.apply(octomap_blob(block()), true, 1, 0, 0.2);
  ASSERT_TRUE(full);
  EXPECT_NE(full->find("resolution 0.100000 m is not the message's 0.200000 m"), std::string::npos) << *full;
  EXPECT_TRUE(map.empty());
  EXPECT_TRUE(map.apply({}, true, 1, 0, 0.1));
}

// A real blob passes the runtime's check of the OctoMap header against the message.
TEST(OctomapMap, RealBlobPassesTheContractsHeaderCheck) {
  msg::MapUpdate update;
  update.version(1);
  update.full(true);
  update.resolution(0.1);
  update.octomap_binary(octomap_blob(block()));
  EXPECT_FALSE(runtime::validation_error(update));
}

TEST(OctomapMap, UnreadableBlobIsRefusedAndLeavesTheMap) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0, 0.1));
  const auto error = map.apply({1, 2, 3, 4}, true, 2, 0, 0.1);
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("cannot be read"), std::string::npos);
  EXPECT_EQ(map.version(), 1u);
}

// Found by tests/fuzz (fuzz_map_update): OcTree::readBinary trusts the node data and reads
// on past its end into uninitialised bytes (a 265-byte update kept the planner busy beyond
// the fuzzer's 10 s timeout, building an ever larger tree), recursing once per level. A
// blob whose data does not hold the tree its header announces is refused before.
TEST(OctomapMap, NodeDataThatDoesNotHoldTheTreeIsRefused) {
  const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize ";
  auto blob = [&](unsigned size, const std::vector<std::uint8_t>& data) {
    const std::string text = header + std::to_string(size) + "\nres 0.1\ndata\n";
    std::vector<std::uint8_t> bytes(text.begin(), text.end());
    bytes.insert(bytes.end(), data.begin(), data.end());
    return bytes;
  };
  OctomapMap map;
  // The root with 8 inner children, none of them in the data.
  const auto started = std::chrono::steady_clock::now();
  EXPECT_TRUE(map.apply(blob(9, {0xff, 0xff}), true, 1, 0, 0.1));
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(1));
  // Inner nodes down to depth 16, where OctoMap's leaves are.
  std::vector<std::uint8_t> chain;
  for (int level = 0; level < 16; ++level) chain.insert(chain.end(), {0x03, 0x00});
  chain.insert(chain.end(), {0x00, 0x00});
  EXPECT_TRUE(map.apply(blob(17, chain), true, 1, 0, 0.1));
  EXPECT_TRUE(map.apply(blob(2, {0x00, 0x00}), true, 1, 0, 0.1));  // the data holds 1 node
  EXPECT_TRUE(map.empty());
  // The deepest tree: inner nodes down to depth 15, an occupied leaf at 16.
  std::vector<std::uint8_t> deepest;
  for (int level = 0; level < 15; ++level) deepest.insert(deepest.end(), {0x03, 0x00});
  deepest.insert(deepest.end(), {0x02, 0x00});
  EXPECT_FALSE(map.apply(blob(17, deepest), true, 1, 0, 0.1));
  EXPECT_EQ(map.occupied_leaves(), 1u);
  // The 61-byte update whose root is one leaf (tests/conformance/planner_hostile_map.sh)
  // still reads.
  EXPECT_FALSE(map.apply(blob(1, {0x00, 0x00}), true, 2, 0, 0.1));
}

}  // namespace
}  // namespace autotrans::planner

namespace autotrans::planner {
namespace {

// The participant's local field (map_region): the box of the points raised by the hanging
// system and grown by the margin, clipped to the bounds.
TEST(MapRegion, GrowsThePointsBoxByTheMarginAndTheHangingHeightWithinTheBounds) {
  const scenario::Bounds bounds{Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(10, 10, 5)};
  const scenario::Bounds region =
      map_region({Eigen::Vector3d(1, 2, 1), Eigen::Vector3d(4, -1, 1.5)}, 1.0, kHanging, bounds);
  EXPECT_TRUE(region.min.isApprox(Eigen::Vector3d(0, -2, 0)));
  EXPECT_TRUE(region.max.isApprox(Eigen::Vector3d(5, 3, 2.5 + kHanging)));
  EXPECT_TRUE(contains(bounds, region));
  EXPECT_FALSE(contains(region, bounds));
  EXPECT_EQ(map_region({Eigen::Vector3d(0, 0, 1)}, 50.0, kHanging, bounds), bounds);
  EXPECT_THROW((void)map_region({}, 1.0, kHanging, bounds), std::invalid_argument);
  EXPECT_THROW((void)map_region({Eigen::Vector3d(0, 0, std::nan(""))}, 1.0, kHanging, bounds), std::invalid_argument);
}

// The local field is conservative: the region's faces are walls, so wherever both fields
// exist the local one never reads more clearance than the one over the whole bounds,
// also next to a face with an obstacle just beyond it; and deep inside, away from that
// wall, it reads the same.
TEST(MapRegion, ALocalFieldNeverReadsMoreClearanceThanTheWholeOne) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0, 0.1));  // x in [1, 1.5]
  const scenario::Bounds bounds{Eigen::Vector3d(-4, -2, 0), Eigen::Vector3d(4, 2, 3)};
  const scenario::Bounds region = map_region({Eigen::Vector3d(-0.8, 0, 1)}, 1.5, kHanging, bounds);  // x <= 0.7: the block 0.3 m beyond
  ASSERT_LT(region.max.x(), 1.0);
  OccupancyGrid whole_grid, local_grid;
  map.rasterize(bounds.min, bounds.max, 0.1, whole_grid);
  map.rasterize(region.min, region.max, 0.1, local_grid);
  const Esdf whole(whole_grid, EsdfParams{}), local(local_grid, EsdfParams{});
  int compared = 0, equal_deep_inside = 0;
  for (double x = region.min.x(); x <= region.max.x(); x += 0.05)
    for (double y = region.min.y(); y <= region.max.y(); y += 0.1)
      for (double z = 0.05; z <= region.max.z(); z += 0.1) {
        const Eigen::Vector3d p(x, y, z);
        ASSERT_LE(local.distance(p), whole.distance(p) + 1e-6) << p.transpose();
        ++compared;
        // Faces of the region that are not faces of the bounds: x and y here.
        const double to_own_face = std::min({x - region.min.x(), region.max.x() - x, y - region.min.y(), region.max.y() - y});
        if (to_own_face > whole.distance(p) + 0.2) {
          EXPECT_NEAR(local.distance(p), whole.distance(p), 1e-6) << p.transpose();
          ++equal_deep_inside;
        }
      }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(equal_deep_inside, 100);
}

}  // namespace
}  // namespace autotrans::planner

namespace autotrans::planner {
namespace {

// The participant's local field rebuilds only when it must: the map changed, or the box
// needed is not inside the one built; a box inside it reuses it; cover_whole spans the
// bounds. The field is the rasterised map's ESDF over that box.
TEST(MapField, RebuildsOnlyForANewMapOrABoxItDoesNotHold) {
  OctomapMap map;
  ASSERT_FALSE(map.apply(octomap_blob(block()), true, 1, 0, 0.1));  // x in [1, 1.5]
  const scenario::Bounds bounds{Eigen::Vector3d(-6, -3, 0), Eigen::Vector3d(6, 3, 3)};
  MapField field(bounds, 1.0, kHanging, EsdfParams{});
  EXPECT_FALSE(field.ready());
  EXPECT_THROW((void)field.esdf(), std::logic_error);
  EXPECT_TRUE(field.cover(map, {Eigen::Vector3d(-1, 0, 1), Eigen::Vector3d(2.5, 0, 1)}));
  EXPECT_TRUE(field.ready());
  EXPECT_FALSE(field.whole());
  EXPECT_EQ(field.region(), map_region({Eigen::Vector3d(-1, 0, 1), Eigen::Vector3d(2.5, 0, 1)}, 1.0, kHanging, bounds));
  // The block lies inside: the field sees it like a whole-bounds one.
  EXPECT_LT(field.esdf().distance(Eigen::Vector3d(1.25, 0, 1)), 0.0);
  EXPECT_NEAR(field.esdf().distance(Eigen::Vector3d(0.5, 0, 1)), 0.5, 0.06);
  // A smaller box (the vehicle moved on): no rebuild.
  EXPECT_FALSE(field.cover(map, {Eigen::Vector3d(2.0, 0, 1)}));
  EXPECT_EQ(field.builds(), 1);
  // A new map version: rebuilt, over the box now needed.
  field.map_changed();
  EXPECT_TRUE(field.cover(map, {Eigen::Vector3d(2.0, 0, 1)}));
  EXPECT_EQ(field.region(), map_region({Eigen::Vector3d(2.0, 0, 1)}, 1.0, kHanging, bounds));
  // A goal beyond the box: rebuilt larger.
  EXPECT_TRUE(field.cover(map, {Eigen::Vector3d(2.0, 0, 1), Eigen::Vector3d(-4, 0, 1)}));
  EXPECT_EQ(field.builds(), 3);
  EXPECT_TRUE(field.cover_whole(map));
  EXPECT_TRUE(field.whole());
  EXPECT_FALSE(field.cover(map, {Eigen::Vector3d(5, 2, 1)}));  // inside the whole bounds
  EXPECT_THROW(MapField(bounds, 0.0, kHanging, EsdfParams{}), std::invalid_argument);
  EXPECT_THROW((void)field.cover(OctomapMap{}, {}), std::logic_error);
}

}  // namespace
}  // namespace autotrans::planner
