// The mapper's fusion (OctoMap's update), its update policy, and its blobs as the
// planner reads them: full + incremental updates applied to planner::OctomapMap give
// the same rasterised grid as the mapper's full tree, voxel for voxel.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "autotrans/mapper/mapper.hpp"
#include "autotrans/planner/occupancy_grid.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::mapper {
namespace {

// Points of a flat wall seen by a sensor: the plane x = distance of the sensor frame,
// y and z in [-half, half] every `step` m, minus those inside `hole` (|y|, |z| < hole).
std::vector<float> wall(double distance, double half, double step, double hole = 0.0) {
  std::vector<float> xyz;
  for (double y = -half; y <= half + 1e-9; y += step)
    for (double z = -half; z <= half + 1e-9; z += step) {
      if (std::abs(y) < hole && std::abs(z) < hole) continue;
      xyz.insert(xyz.end(), {static_cast<float>(distance), static_cast<float>(y), static_cast<float>(z)});
    }
  return xyz;
}

void fuse(Mapper& mapper, const std::vector<float>& xyz, const Eigen::Vector3d& position, double yaw) {
  mapper.fuse(xyz.data(), xyz.size() / 3, position, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
              8.0);
}

bool occupied_at(const octomap::OcTree& tree, double x, double y, double z) {
  const octomap::OcTreeNode* node = tree.search(x, y, z);
  return node && tree.isNodeOccupied(node);
}

TEST(Mapper, FusesHitsAsOccupiedRaysAsFreeAndLeavesTheRestUnknown) {
  Mapper mapper(MapperParams{});
  // Sensor at (0.02, 0, 1.02) looking along +y (yaw 90 degrees): the wall is the plane
  // y = 3.05, inside the leaves [3.0, 3.1) (points off the leaf faces).
  for (int i = 0; i < 3; ++i) fuse(mapper, wall(3.05, 1.0, 0.05), {0.02, 0, 1.02}, M_PI / 2);
  const octomap::OcTree& tree = mapper.tree();
  EXPECT_TRUE(occupied_at(tree, 0.05, 3.05, 1.05));
  EXPECT_TRUE(occupied_at(tree, 0.55, 3.05, 1.55));
  ASSERT_NE(tree.search(0.05, 1.55, 1.05), nullptr);
  EXPECT_FALSE(occupied_at(tree, 0.05, 1.55, 1.05));  // the rays passed here
  EXPECT_EQ(tree.search(0.05, 4.05, 1.05), nullptr);  // behind the wall: never seen
  // Three hits from log-odds 0 with OctoMap's default sensor model: 3 logit(0.7).
  const octomap::OcTreeNode* hit = tree.search(0.05, 3.05, 1.05);
  EXPECT_NEAR(hit->getLogOdds(), 3.0 * std::log(0.7 / 0.3), 1e-5);
  EXPECT_EQ(mapper.counters().clouds_fused, 3u);
  EXPECT_EQ(mapper.counters().points_fused, 3u * 41u * 41u);
}

TEST(Mapper, CutsRaysAtTheSmallerOfItsAndTheCloudsMaxRange) {
  MapperParams params;
  params.max_range = 2.0;
  Mapper mapper(params);
  const std::vector<float> far = wall(3.05, 0.5, 0.05);
  mapper.fuse(far.data(), far.size() / 3, {0, 0, 0}, Eigen::Quaterniond::Identity(), 8.0);
  EXPECT_EQ(mapper.tree().search(3.05, 0.05, 0.05), nullptr);  // beyond 2 m: no hit
  ASSERT_NE(mapper.tree().search(1.55, 0.05, 0.05), nullptr);
  EXPECT_FALSE(occupied_at(mapper.tree(), 1.55, 0.05, 0.05));
  EXPECT_EQ(mapper.tree().search(2.55, 0.05, 0.05), nullptr);
  Mapper sensor_limited(MapperParams{});
  sensor_limited.fuse(far.data(), far.size() / 3, {0, 0, 0}, Eigen::Quaterniond::Identity(), 1.0);
  EXPECT_EQ(sensor_limited.tree().search(1.55, 0.05, 0.05), nullptr);
}

TEST(Mapper, DropsNonFinitePoints) {
  Mapper mapper(MapperParams{});
  std::vector<float> xyz = wall(2.0, 0.2, 0.1);
  xyz[4] = std::nanf("");
  xyz[9] = INFINITY;
  mapper.fuse(xyz.data(), xyz.size() / 3, {0, 0, 0}, Eigen::Quaterniond::Identity(), 8.0);
  EXPECT_EQ(mapper.counters().points_dropped, 2u);
  EXPECT_EQ(mapper.counters().points_fused, xyz.size() / 3 - 2);
}

TEST(Mapper, PublishesAFullMapFirstThenIncrementsThenAFullMapEveryPeriod) {
  MapperParams params;
  params.full_period_s = 2.0;
  Mapper mapper(params);
  EXPECT_TRUE(mapper.next_update(0.0)->full);  // the empty map: a reader learns there is a mapper
  EXPECT_FALSE(mapper.next_update(0.1));       // nothing changed, nothing due
  fuse(mapper, wall(3.0, 0.5, 0.05), {0, 0, 1}, 0.0);
  const auto first = mapper.next_update(0.2);
  ASSERT_TRUE(first);
  // The tree went from empty to a frustum: the change is the whole tree, a full map is smaller.
  EXPECT_TRUE(first->full);
  fuse(mapper, wall(3.0, 0.5, 0.05), {0.3, 0, 1}, 0.0);
  const auto second = mapper.next_update(0.3);
  ASSERT_TRUE(second);
  EXPECT_FALSE(second->full);
  EXPECT_EQ(second->version, 3u);
  EXPECT_EQ(second->base_version, 2u);
  EXPECT_GT(second->changed_voxels, 0u);
  EXPECT_LT(second->octomap_binary.size(), mapper.full_blob().size());
  EXPECT_FALSE(mapper.next_update(1.0));  // nothing new: no update, even with an increment out
  fuse(mapper, wall(3.2, 0.5, 0.05), {0.3, 0.2, 1}, 0.0);
  const auto due = mapper.next_update(2.2);  // 2 s after the last full map, an increment went out
  ASSERT_TRUE(due);
  EXPECT_TRUE(due->full);
  EXPECT_EQ(due->version, 4u);
  EXPECT_FALSE(mapper.next_update(5.0));  // no increment since that full map: nothing to recover from
  EXPECT_TRUE(mapper.next_update(5.0, true)->full);
  EXPECT_EQ(mapper.counters().updates, 5u);
  EXPECT_EQ(mapper.counters().full_updates, 4u);
}

TEST(Mapper, AnIncrementOverTheVoxelLimitGoesOutAsAFullMap) {
  MapperParams params;
  params.max_incremental_voxels = 10;
  Mapper mapper(params);
  fuse(mapper, wall(3.0, 1.0, 0.05), {0, 0, 1}, 0.0);
  ASSERT_TRUE(mapper.next_update(0.0)->full);
  fuse(mapper, wall(3.0, 1.0, 0.05), {0, 0.5, 1}, 0.0);
  const auto next = mapper.next_update(0.1);
  ASSERT_TRUE(next);
  EXPECT_TRUE(next->full);
  EXPECT_EQ(next->changed_voxels, 0u);
}

// Differing voxels of two grids of the same shape.
long differing(const planner::OccupancyGrid& a, const planner::OccupancyGrid& b) {
  EXPECT_EQ(a.size, b.size);
  long count = 0;
  for (std::size_t i = 0; i < a.occupied.size(); ++i) count += a.occupied[i] != b.occupied[i];
  return count;
}

long occupied_count(const planner::OccupancyGrid& grid) {
  long count = 0;
  for (auto v : grid.occupied) count += v != 0;
  return count;
}

TEST(Mapper, FullAndIncrementalUpdatesGiveThePlannerTheMappersGridExactly) {
  const Eigen::Vector3d lo(-6, -6, 0), hi(6, 6, 4);
  planner::OctomapMap planner_map(planner::MapUpdateLimits{{lo, hi}});
  Mapper mapper(MapperParams{});
  int increments = 0, fulls = 0;
  long worst = 0;
  // A flight past a wall with a door; halfway the door closes (free -> occupied), later
  // the wall moves back 1 m (occupied -> free where it stood, seen through by the rays).
  for (int frame = 0; frame < 60; ++frame) {
    const double t = 0.05 * frame;
    const Eigen::Vector3d position(-2.0 + 0.04 * frame, 0.02 * frame, 1.2);
    const double distance = frame < 35 ? 3.55 : 4.55;
    const double hole = frame < 20 ? 0.4 : 0.0;
    fuse(mapper, wall(distance - position.x(), 2.0, 0.04, hole), position, 0.0);
    const auto update = mapper.next_update(t);
    if (!update) continue;
    (update->full ? fulls : increments)++;
    const auto refused =
        planner_map.apply(update->octomap_binary, update->full, update->version, update->base_version, 0.1);
    ASSERT_FALSE(refused) << *refused;
    planner::OctomapMap reference;
    ASSERT_FALSE(reference.apply(mapper.full_blob(), true, 1, 0, 0.1));
    planner::OccupancyGrid mine, theirs;
    planner_map.rasterize(lo, hi, 0.1, mine);
    reference.rasterize(lo, hi, 0.1, theirs);
    worst = std::max(worst, differing(mine, theirs));
    if (frame == 59) {
      EXPECT_GT(occupied_count(mine), occupied_count(theirs) / 2);
      // The old wall plane is free again, the door closed (on the new wall), the new wall occupied.
      const auto at = [&](double x, double y, double z) {
        const Eigen::Vector3i v = ((Eigen::Vector3d(x, y, z) - mine.origin) / 0.1).cast<int>();
        return mine.occupied[mine.index(v.x(), v.y(), v.z())] != 0;
      };
      EXPECT_FALSE(at(3.55, 0.35, 1.25));
      EXPECT_TRUE(at(4.55, 0.35, 1.25));
      EXPECT_TRUE(at(4.55, 1.05, 0.55));
    }
  }
  std::printf("%d increments and %d full maps applied; at most %ld voxels differed after an update\n", increments,
              fulls, worst);
  EXPECT_EQ(worst, 0) << "voxels where the planner's grid differs from the mapper's full tree";
  EXPECT_GE(increments, 40);
  EXPECT_GE(fulls, 2);
  EXPECT_EQ(planner_map.version(), mapper.version());
}

TEST(Mapper, AnIncrementOnAnotherBaseIsRefusedAndChangesNothing) {
  Mapper mapper(MapperParams{});
  planner::OctomapMap planner_map;
  fuse(mapper, wall(3.0, 1.0, 0.05), {0, 0, 1}, 0.0);
  const auto v1 = mapper.next_update(0.0);
  ASSERT_FALSE(planner_map.apply(v1->octomap_binary, v1->full, v1->version, v1->base_version, 0.1));
  fuse(mapper, wall(3.0, 1.0, 0.05), {0, 0.3, 1}, 0.0);
  const auto v2 = mapper.next_update(0.1);  // missed by the planner
  ASSERT_FALSE(v2->full);
  fuse(mapper, wall(2.5, 1.0, 0.05), {0, 0.6, 1}, 0.0);
  const auto v3 = mapper.next_update(0.2);
  ASSERT_FALSE(v3->full);
  ASSERT_EQ(v3->base_version, 2u);
  planner::OccupancyGrid before, after;
  planner_map.rasterize({-4, -4, 0}, {4, 4, 3}, 0.1, before);
  const auto refused = planner_map.apply(v3->octomap_binary, false, v3->version, v3->base_version, 0.1);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("applies to version 2, the planner holds 1"), std::string::npos) << *refused;
  EXPECT_EQ(planner_map.version(), 1u);
  planner_map.rasterize({-4, -4, 0}, {4, 4, 3}, 0.1, after);
  EXPECT_EQ(differing(before, after), 0);
}

TEST(Mapper, AnEmptyMapIsAMapThePlannerTakes) {
  Mapper mapper(MapperParams{});
  mapper.fuse(nullptr, 0, {0, 0, 1}, Eigen::Quaterniond::Identity(), 8.0);
  const auto update = mapper.next_update(0.0);
  ASSERT_TRUE(update && update->full);
  planner::OctomapMap planner_map;
  ASSERT_FALSE(planner_map.apply(update->octomap_binary, true, update->version, 0, update->resolution));
  EXPECT_FALSE(planner_map.empty());
  EXPECT_EQ(planner_map.occupied_leaves(), 0u);
}

// config/mapper.yaml against the schema.
runtime::Params params_of(const std::string& text, const std::string& path) {
  std::ofstream(path) << text;
  runtime::Params values(MapperParams::schema());
  values.load_file(path);
  return values;
}

TEST(MapperParams, TheShippedFileLoadsAndHoldsTheDefaults) {
  runtime::Params values(MapperParams::schema());
  values.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/mapper.yaml");
  const MapperParams p = MapperParams::from(values), d;
  EXPECT_EQ(p.resolution, d.resolution);
  EXPECT_EQ(p.prob_hit, d.prob_hit);
  EXPECT_EQ(p.prob_miss, d.prob_miss);
  EXPECT_EQ(p.clamping_min, d.clamping_min);
  EXPECT_EQ(p.clamping_max, d.clamping_max);
  EXPECT_EQ(p.occupancy_threshold, d.occupancy_threshold);
  EXPECT_EQ(p.max_range, d.max_range);
  EXPECT_EQ(p.discretize, d.discretize);
  EXPECT_EQ(p.rate_hz, d.rate_hz);
  EXPECT_EQ(p.full_period_s, d.full_period_s);
  EXPECT_EQ(p.max_incremental_voxels, d.max_incremental_voxels);
  EXPECT_EQ(p.checkpoint_file, d.checkpoint_file);
  EXPECT_EQ(p.checkpoint_period_s, d.checkpoint_period_s);
}

// The file `text` is refused at `line`, `key` (by the schema or by MapperParams::from).
void expect_refused(const std::string& text, int line, const std::string& key) {
  const std::string path = ::testing::TempDir() + "/mapper_bad.yaml";
  try {
    MapperParams::from(params_of(text, path));
    ADD_FAILURE() << "accepted: " << text;
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.file(), path) << error.what();
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_EQ(error.key(), key) << error.what();
  }
}

TEST(MapperParams, BadInputNamesFileLineAndKey) {
  expect_refused("resolution: 0.1\nprob_hti: 0.7\n", 2, "prob_hti");                 // a typo
  expect_refused("resolution: 0.1\nprob_miss: 0.6\n", 2, "prob_miss");               // a miss above 0.5
  expect_refused("occupancy_threshold: 0.5\nclamping_max: 0.45\n", 2, "clamping_max");  // below the threshold
}

}  // namespace
}  // namespace autotrans::mapper
