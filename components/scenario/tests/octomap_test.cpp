// OctoMap obstacles: OcTrees built here and written to .bt/.ot files, loaded through
// a scenario; leaf counts, exact leaf-cube distances, the VoxelGrid raycast (empty
// space skipping) against a brute-force first hit over the leaf cubes; the real
// geb079.bt map against a brute-force scan; corrupt files.
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"
#include "geometry.hpp"
#include "voxel_grid.hpp"

namespace autotrans::scenario {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
using Key = std::array<int, 3>;  // voxel index: the voxel spans [k res, (k + 1) res)

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::absolute(fs::path(::testing::TempDir()) / ("octomap_test_" + name))
                           .lexically_normal();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// ---- Brute-force references ----

// First t >= 0 at which o + t d is in the closed box [lo, hi].
bool ref_ray_box(const Vector3d& o, const Vector3d& d, const Vector3d& lo, const Vector3d& hi,
                 double& t) {
  double t_in = 0.0, t_out = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    double t1 = (lo[i] - o[i]) / d[i], t2 = (hi[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    t_in = std::max(t_in, t1);
    t_out = std::min(t_out, t2);
  }
  if (t_in > t_out) return false;
  t = t_in;
  return true;
}

std::optional<double> ref_first_hit(const std::vector<Aabb>& cubes, const Vector3d& o,
                                    const Vector3d& d, double t_max) {
  double best = kInf;
  for (const Aabb& c : cubes) {
    double t = 0.0;
    if (ref_ray_box(o, d, c.lo, c.hi, t)) best = std::min(best, t);
  }
  if (best > t_max) return std::nullopt;
  return best;
}

double ref_box_sd(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return -(p - lo).cwiseMin(hi - p).minCoeff();
}

double ref_signed_distance(const std::vector<Aabb>& cubes, const Bounds& bounds, const Vector3d& p) {
  double best = -ref_box_sd(p, bounds.min, bounds.max);
  for (const Aabb& c : cubes) best = std::min(best, ref_box_sd(p, c.lo, c.hi));
  return best;
}

// Bounds exit of a ray from inside the bounds.
double ref_bounds_exit(const Bounds& b, const Vector3d& o, const Vector3d& d) {
  double exit = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0.0) exit = std::min(exit, (b.max[i] - o[i]) / d[i]);
    if (d[i] < 0.0) exit = std::min(exit, (b.min[i] - o[i]) / d[i]);
  }
  return exit;
}

// Occupied leaves of a tree as cubes, shifted by offset.
std::vector<Aabb> occupied_cubes(const octomap::OcTree& tree, const Vector3d& offset = Vector3d::Zero()) {
  std::vector<Aabb> cubes;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Vector3d c = Vector3d(it.getX(), it.getY(), it.getZ()) + offset;
    const double h = 0.5 * it.getSize();
    cubes.push_back({c.array() - h, c.array() + h});
  }
  return cubes;
}

// Number of leaves after OctoMap's pruning: maximal aligned 2^L blocks that are full.
std::size_t pruned_leaf_count(const std::set<Key>& voxels) {
  std::set<Key> level = voxels;
  std::size_t leaves = 0;
  for (int l = 0; l < 16 && !level.empty(); ++l) {
    std::map<Key, int> children;
    for (const Key& k : level) {
      // floor division by 2 (keys may be negative)
      const Key parent{k[0] >> 1, k[1] >> 1, k[2] >> 1};
      ++children[parent];
    }
    std::set<Key> next;
    for (const auto& [parent, count] : children) {
      if (count == 8) next.insert(parent);
    }
    for (const Key& k : level) {
      if (!next.count(Key{k[0] >> 1, k[1] >> 1, k[2] >> 1})) ++leaves;
    }
    level = std::move(next);
  }
  return leaves + level.size();
}

// ---- A small test map ----

struct SmallMap {
  double resolution;
  std::set<Key> voxels;  // occupied finest voxels
  Key isolated;          // a voxel with no neighbour within 4 voxels
  Key block_lo;          // a full, aligned 4x4x4 block from here (one leaf)
};

// Random voxels (with neighbours, forming walls and edges), a thin wall, a full
// aligned 4x4x4 block (pruned into one leaf of 4 res) and an isolated voxel.
SmallMap make_small_map(double resolution, unsigned seed) {
  SmallMap map;
  map.resolution = resolution;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ui(-12, 11), uj(-8, 7), uk(0, 7);
  for (int n = 0; n < 160; ++n) map.voxels.insert({ui(rng), uj(rng), uk(rng)});
  for (int j = -8; j < 8; ++j)
    for (int k = 0; k < 6; ++k) {
      if ((j + k) % 5 != 0) map.voxels.insert({-16, j, k});  // a wall with holes
    }
  map.block_lo = {16, 0, 0};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) map.voxels.insert({16 + i, j, k});
  map.isolated = {28, 12, 3};
  map.voxels.insert(map.isolated);
  return map;
}

octomap::OcTree build_tree(const SmallMap& map) {
  octomap::OcTree tree(map.resolution);
  for (const Key& k : map.voxels) {
    tree.updateNode(octomap::point3d(static_cast<float>((k[0] + 0.5) * map.resolution),
                                     static_cast<float>((k[1] + 0.5) * map.resolution),
                                     static_cast<float>((k[2] + 0.5) * map.resolution)),
                    true);
  }
  return tree;
}

// Writes DIR/maps/small.bt and DIR/scenario.yaml referring to it as maps/small.bt.
fs::path write_small_scenario(const fs::path& dir, const SmallMap& map, const std::string& offset,
                              const std::string& extension = ".bt") {
  octomap::OcTree tree = build_tree(map);
  fs::create_directories(dir / "maps");
  const fs::path bt = dir / "maps" / ("small" + extension);
  if (extension == ".bt") {
    EXPECT_TRUE(tree.writeBinary(bt.string()));
  } else {
    EXPECT_TRUE(tree.write(bt.string()));
  }
  const fs::path file = dir / "scenario.yaml";
  std::ofstream out(file);
  out << "format: autotrans-scenario/1\nname: small-octomap\n"
         "bounds: {min: [-20, -20, -5], max: [20, 20, 15]}\n"
         "start: {payload: [0, 0, 1]}\ngoal: {payload: [1, 1, 1]}\n"
         "obstacles:\n  - octomap: {file: maps/small"
      << extension << ", offset: " << offset << "}\n";
  out.close();
  return file;
}

std::vector<Aabb> expected_cubes_from_file(const std::string& bt, const Vector3d& offset) {
  octomap::OcTree tree(0.1);
  EXPECT_TRUE(tree.readBinary(bt));
  return occupied_cubes(tree, offset);
}

TEST(OctomapLoad, LeafCountAndExactLeafDistances) {
  const SmallMap map = make_small_map(0.25, 1);
  const fs::path dir = temp_dir("small");
  const Scenario s = load_scenario(write_small_scenario(dir, map, "[0, 0, 0]").string());
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(std::get<OctomapFile>(s.obstacles[0]).file, (dir / "maps" / "small.bt").string());
  const World world(s);

  const std::size_t expected = pruned_leaf_count(map.voxels);
  EXPECT_EQ(world.octomap_leaf_count(), expected);
  // The 4x4x4 block is one leaf, so there are 63 leaves fewer than voxels at least.
  EXPECT_LE(expected + 63, map.voxels.size());

  const double r = map.resolution;
  const Key& v = map.isolated;
  const Vector3d lo(v[0] * r, v[1] * r, v[2] * r);
  const Vector3d centre = lo + Vector3d::Constant(0.5 * r);
  // Above the top face, beside the +x face, off an edge, off a corner, inside.
  EXPECT_NEAR(world.signed_distance(centre + Vector3d(0, 0, 0.5 * r + 0.3)), 0.3, 1e-12);
  EXPECT_NEAR(world.signed_distance(centre + Vector3d(0.5 * r + 0.17, 0.05, -0.02)), 0.17, 1e-12);
  EXPECT_NEAR(world.signed_distance(centre + Vector3d(-0.5 * r - 0.3, -0.5 * r - 0.4, 0.0)), 0.5, 1e-12);
  EXPECT_NEAR(world.signed_distance(lo - Vector3d(0.1, 0.2, 0.2)), 0.3, 1e-12);
  EXPECT_NEAR(world.signed_distance(centre), -0.5 * r, 1e-12);
  EXPECT_NEAR(world.signed_distance(centre + Vector3d(0.1, 0, 0)), -0.5 * r + 0.1, 1e-12);
  // Centre of the pruned block: depth 2 res into a single leaf cube (64 separate
  // cubes would give only res / 2).
  const Vector3d block_centre = Vector3d(map.block_lo[0], map.block_lo[1], map.block_lo[2]) * r +
                                Vector3d::Constant(2.0 * r);
  EXPECT_NEAR(world.signed_distance(block_centre), -2.0 * r, 1e-12);

  // Contact names the leaf.
  const auto contact = world.sphere_contact(centre + Vector3d(0, 0, 0.5 * r + 0.05), 0.1);
  ASSERT_TRUE(contact.has_value());
  char name[128];
  std::snprintf(name, sizeof name, "obstacle 0 (octomap leaf at (%.3f, %.3f, %.3f))", centre.x(),
                centre.y(), centre.z());
  EXPECT_EQ(contact->obstacle, name);
  EXPECT_NEAR(contact->depth, 0.05, 1e-12);
  EXPECT_NEAR((contact->point - (centre + Vector3d(0, 0, 0.5 * r))).norm(), 0.0, 1e-12);
}

TEST(OctomapLoad, SignedDistanceAndClearanceMatchBruteForceWithOffset) {
  const SmallMap map = make_small_map(0.1, 2);
  const fs::path dir = temp_dir("offset");
  const Scenario s = load_scenario(write_small_scenario(dir, map, "[0.5, -0.25, 0.125]").string());
  const World world(s);
  const auto cubes = expected_cubes_from_file((dir / "maps" / "small.bt").string(), {0.5, -0.25, 0.125});
  ASSERT_EQ(world.octomap_leaf_count(), cubes.size());
  EXPECT_EQ(cubes.size(), pruned_leaf_count(map.voxels));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-2.0, 3.5), uy(-1.3, 1.3), uz(-0.2, 1.2), unit(-1.0, 1.0);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p(ux(rng), uy(rng), uz(rng));
    const double expected = ref_signed_distance(cubes, s.bounds, p);
    ASSERT_NEAR(world.signed_distance(p), expected, 1e-12) << p.transpose();
    if (expected < 0.0) ++inside;
    if (i % 4 == 0) {
      const Vector3d q = p + 0.6 * Vector3d(unit(rng), unit(rng), unit(rng));
      double ref = std::min(-ref_box_sd(p, s.bounds.min, s.bounds.max), -ref_box_sd(q, s.bounds.min, s.bounds.max));
      for (const Aabb& c : cubes) {
        const Vector3d centre = 0.5 * (c.lo + c.hi), h = 0.5 * (c.hi - c.lo);
        ref = std::min(ref, geometry::box_segment_minimum(p - centre, q - centre, h).clearance);
      }
      ASSERT_NEAR(world.segment_clearance(p, q), ref, 1e-12) << p.transpose() << " -> " << q.transpose();
    }
  }
  EXPECT_GT(inside, 20);
}

TEST(OctomapLoad, OtFileLoadsTheSameLeaves) {
  const SmallMap map = make_small_map(0.25, 1);
  const fs::path dir_bt = temp_dir("as_bt"), dir_ot = temp_dir("as_ot");
  const World bt(load_scenario(write_small_scenario(dir_bt, map, "[0, 0, 0]", ".bt").string()));
  const World ot(load_scenario(write_small_scenario(dir_ot, map, "[0, 0, 0]", ".ot").string()));
  EXPECT_EQ(ot.octomap_leaf_count(), bt.octomap_leaf_count());
  EXPECT_EQ(ot.octomap_leaf_count(), pruned_leaf_count(map.voxels));
  const Vector3d p(1.01, 0.33, 0.77);
  EXPECT_EQ(ot.signed_distance(p), bt.signed_distance(p));
}

TEST(OctomapLoad, TwoOctomapObstaclesAndOtherKinds) {
  // The same map twice (second copy shifted by 5 m in x) after a sphere: leaves of
  // both count, contacts name the right obstacle index, rays see both grids.
  const SmallMap map = make_small_map(0.25, 1);
  const fs::path dir = temp_dir("two_maps");
  write_small_scenario(dir, map, "[0, 0, 0]");
  const fs::path file = dir / "two.yaml";
  {
    std::ofstream out(file);
    out << "format: autotrans-scenario/1\nname: two-maps\n"
           "bounds: {min: [-20, -20, -5], max: [20, 20, 15]}\n"
           "start: {payload: [0, 0, 1]}\ngoal: {payload: [1, 1, 1]}\n"
           "obstacles:\n"
           "  - sphere: {center: [-10, -10, 5], radius: 1}\n"
           "  - octomap: {file: maps/small.bt}\n"
           "  - octomap: {file: maps/small.bt, offset: [5, 0, 0]}\n";
  }
  const World world(load_scenario(file.string()));
  const std::size_t once = pruned_leaf_count(map.voxels);
  EXPECT_EQ(world.octomap_leaf_count(), 2 * once);
  const double r = map.resolution;
  const Vector3d centre = Vector3d(map.isolated[0] + 0.5, map.isolated[1] + 0.5, map.isolated[2] + 0.5) * r;
  const Vector3d shifted = centre + Vector3d(5.0, 0.0, 0.0);
  auto contact = world.sphere_contact(shifted, 0.01);
  ASSERT_TRUE(contact.has_value());
  char name[128];
  std::snprintf(name, sizeof name, "obstacle 2 (octomap leaf at (%.3f, %.3f, %.3f))", shifted.x(),
                shifted.y(), shifted.z());
  EXPECT_EQ(contact->obstacle, name);
  EXPECT_NEAR(contact->depth, 0.5 * r + 0.01, 1e-12);
  contact = world.sphere_contact(centre, 0.01);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle.rfind("obstacle 1 (octomap leaf", 0), 0u) << contact->obstacle;
  contact = world.sphere_contact({-10.0, -10.0, 5.5}, 0.1);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 0 (sphere)");
  // Down onto the isolated voxel of each copy from above: its top face.
  for (const Vector3d& c : {centre, shifted}) {
    const auto t = world.raycast(c + Vector3d(0, 0, 3.0), {0, 0, -1}, 10.0);
    ASSERT_TRUE(t.has_value());
    EXPECT_NEAR(*t, 3.0 - 0.5 * r, 1e-9);
  }
}

TEST(OctomapLoad, MapWithoutOccupiedLeaves) {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 10; ++i) tree.updateNode(octomap::point3d(0.05f + 0.1f * static_cast<float>(i), 0.05f, 0.05f), false);
  const fs::path dir = temp_dir("free_only");
  ASSERT_TRUE(tree.writeBinary((dir / "free.bt").string()));
  Scenario s;
  s.name = "free";
  s.bounds = {{-1, -1, -1}, {2, 1, 1}};
  s.obstacles.push_back(OctomapFile{(dir / "free.bt").string(), Vector3d::Zero()});
  const World world(s);
  EXPECT_EQ(world.octomap_leaf_count(), 0u);
  EXPECT_NEAR(world.signed_distance({0.5, 0.05, 0.05}), 0.95, 1e-12);  // faces y = 1 and z = 1
  const auto t = world.raycast({0.0, 0.05, 0.05}, {1, 0, 0}, 10.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0, 1e-12);
}

TEST(OctomapLoad, ColorAndStampedTreesFromOtFiles) {
  const fs::path dir = temp_dir("ot_kinds");
  octomap::ColorOcTree color(0.1);
  octomap::OcTreeStamped stamped(0.1);
  for (int i = 0; i < 7; ++i) {
    const octomap::point3d p(0.05f + 0.2f * static_cast<float>(i), 0.05f, 0.25f);
    color.updateNode(p, true);
    stamped.updateNode(p, true);
  }
  ASSERT_TRUE(color.write((dir / "color.ot").string()));
  ASSERT_TRUE(stamped.write((dir / "stamped.ot").string()));
  for (const char* name : {"color.ot", "stamped.ot"}) {
    Scenario s;
    s.name = name;
    s.bounds = {{-1, -1, -1}, {2, 1, 1}};
    s.obstacles.push_back(OctomapFile{(dir / name).string(), Vector3d::Zero()});
    const World world(s);
    EXPECT_EQ(world.octomap_leaf_count(), 7u) << name;
    // Voxel 0 spans [0, 0.1] x [0, 0.1] x [0.2, 0.3]: 0.1 above its top face.
    EXPECT_NEAR(world.signed_distance({0.05, 0.05, 0.4}), 0.1, 1e-6) << name;
    // From the gap between voxels 0 and 1 to voxel 0's face x = 0.1.
    const auto t = world.raycast({0.15, 0.05, 0.25}, {-1, 0, 0}, 10.0);
    ASSERT_TRUE(t.has_value()) << name;
    EXPECT_NEAR(*t, 0.05, 1e-6) << name;
  }
}

// ---- Raycasts through the VoxelGrid ----

struct RayStats {
  int rays = 0, hits = 0, inside = 0, misses = 0;
};

// Compares VoxelGrid::raycast with the brute-force first hit over the cubes.
void expect_grid_ray(const VoxelGrid& grid, const std::vector<Aabb>& cubes, const Vector3d& o,
                     const Vector3d& d, double t_max, RayStats& stats, const char* what) {
  const auto expected = ref_first_hit(cubes, o, d, t_max);
  double t = -1.0;
  const bool hit = grid.raycast(o, d, t_max, t);
  ++stats.rays;
  ASSERT_EQ(hit, expected.has_value()) << what << ": o " << o.transpose() << " d " << d.transpose()
                                       << " expected " << expected.value_or(-1) << " got " << t;
  if (hit) {
    ASSERT_NEAR(t, *expected, 1e-9) << what << ": o " << o.transpose() << " d " << d.transpose();
    ++(t == 0.0 ? stats.inside : stats.hits);
  } else {
    ++stats.misses;
  }
}

std::vector<Aabb> cubes_of(const SmallMap& map) {
  return occupied_cubes(build_tree(map));
}

class VoxelGridRays : public ::testing::TestWithParam<double> {};

TEST_P(VoxelGridRays, EqualBruteForceFirstHit) {
  const SmallMap map = make_small_map(GetParam(), 4);
  const std::vector<Aabb> cubes = cubes_of(map);
  const VoxelGrid grid(cubes, map.resolution);
  // The grid spans the leaves' bounding box.
  Vector3d lo = cubes.front().lo, hi = cubes.front().hi;
  for (const Aabb& c : cubes) {
    lo = lo.cwiseMin(c.lo);
    hi = hi.cwiseMax(c.hi);
  }
  EXPECT_NEAR((grid.origin() - lo).norm(), 0.0, 1e-12);
  EXPECT_EQ(grid.size()[0], static_cast<int>(std::lround((hi.x() - lo.x()) / map.resolution)));

  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const Vector3d extent = hi - lo;
  const auto in_grid = [&]() {
    return Vector3d(lo + Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(extent));
  };
  const auto around_grid = [&]() {  // in a box three times the grid's size
    return Vector3d(lo - extent + 3.0 * Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(extent));
  };
  const auto random_direction = [&]() { return Vector3d(n(rng), n(rng), n(rng)).normalized(); };
  RayStats stats;

  // Random rays starting inside the grid (some inside occupied voxels).
  for (int i = 0; i < 3000; ++i) expect_grid_ray(grid, cubes, in_grid(), random_direction(), 100.0, stats, "inside");
  // From outside the grid, aimed at a random point of it.
  for (int i = 0; i < 3000; ++i) {
    const Vector3d o = around_grid();
    expect_grid_ray(grid, cubes, o, (in_grid() - o).normalized(), 100.0, stats, "outside");
  }
  // Along the axes, from inside and outside.
  for (int i = 0; i < 600; ++i) {
    Vector3d d = Vector3d::Zero();
    d[i % 3] = (i / 3) % 2 == 0 ? 1.0 : -1.0;
    expect_grid_ray(grid, cubes, i % 4 < 2 ? in_grid() : around_grid(), d, 100.0, stats, "axis");
  }
  // The 26 lattice directions (face, edge and body diagonals).
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vector3d d = Vector3d(dx, dy, dz).normalized();
        for (int i = 0; i < 60; ++i) {
          expect_grid_ray(grid, cubes, i % 2 ? in_grid() : around_grid(), d, 100.0, stats, "diagonal");
        }
      }
  // Near-grazing: parallel to an occupied voxel's face, 1e-7 inside or outside it.
  std::vector<Key> occupied(map.voxels.begin(), map.voxels.end());
  std::uniform_int_distribution<std::size_t> pick(0, occupied.size() - 1);
  const double r = map.resolution;
  for (int i = 0; i < 1500; ++i) {
    const Key& v = occupied[pick(rng)];
    const int normal = i % 3, along = (i / 3) % 3 == normal ? (normal + 1) % 3 : (i / 3) % 3;
    const bool upper = (i / 9) % 2 == 1, just_inside = (i / 18) % 2 == 1;
    Vector3d o((v[0] + unit(rng)) * r, (v[1] + unit(rng)) * r, (v[2] + unit(rng)) * r);
    const double plane = (v[static_cast<std::size_t>(normal)] + (upper ? 1 : 0)) * r;
    o[normal] = plane + (upper == just_inside ? -1e-7 : 1e-7);
    o[along] -= 3.0 * r + unit(rng) * extent[along];
    Vector3d d = Vector3d::Zero();
    d[along] = 1.0;
    if (i % 2) {  // also slightly slanted within the face plane
      d[3 - normal - along] = 0.05;
      d.normalize();
    }
    expect_grid_ray(grid, cubes, o, d, 100.0, stats, "grazing");
  }
  // A short t_max ends the ray early.
  for (int i = 0; i < 1000; ++i) expect_grid_ray(grid, cubes, in_grid(), random_direction(), 0.3, stats, "short");

  EXPECT_GT(stats.hits, 3000);
  EXPECT_GT(stats.misses, 1500);
  EXPECT_GT(stats.inside, 30);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, VoxelGridRays, ::testing::Values(0.25, 0.1, 0.08));

TEST(VoxelGridEdgeCases, RaysOnFacePlanesAndLatticeLines) {
  // Resolution 0.25: face planes are exact. A ray lying in a face plane touches the
  // closed cube; check what the grid does against both readings.
  const double r = 0.25;
  const std::vector<Aabb> cubes{{Vector3d(0, 0, 0), Vector3d(r, r, r)},
                                {Vector3d(4 * r, 0, 0), Vector3d(5 * r, r, r)},
                                {Vector3d(2 * r, 2 * r, 2 * r), Vector3d(3 * r, 3 * r, 3 * r)}};
  const VoxelGrid grid(cubes, r);
  double t = -1;
  // Through the middle of the first cube's row: hits cube 0 at x = 0.
  ASSERT_TRUE(grid.raycast({-1.0, 0.5 * r, 0.5 * r}, {1, 0, 0}, 10.0, t));
  EXPECT_NEAR(t, 1.0, 1e-12);
  // From between cubes 0 and 1 toward +x: cube 1 at x = 4r.
  ASSERT_TRUE(grid.raycast({2 * r, 0.5 * r, 0.5 * r}, {1, 0, 0}, 10.0, t));
  EXPECT_NEAR(t, 2 * r, 1e-12);
  // Toward -x: cube 0's face at x = r.
  ASSERT_TRUE(grid.raycast({3.5 * r, 0.5 * r, 0.5 * r}, {-1, 0, 0}, 10.0, t));
  EXPECT_NEAR(t, 2.5 * r, 1e-12);
  // Body diagonal through the cube corners (0,0,0) .. (3r,3r,3r): meets cube 0 at its
  // corner, from outside the grid.
  const Vector3d diagonal = Vector3d(1, 1, 1).normalized();
  ASSERT_TRUE(grid.raycast(Vector3d::Constant(-1.0), diagonal, 10.0, t));
  EXPECT_NEAR(t, std::sqrt(3.0), 1e-12);
  // Starting at (r, r, r) (cube 0's far corner) going on: cube 2 at (2r, 2r, 2r).
  ASSERT_TRUE(grid.raycast(Vector3d::Constant(1.5 * r), diagonal, 10.0, t));
  EXPECT_NEAR(t, 0.5 * r * std::sqrt(3.0), 1e-12);
  // Misses: above all cubes, beyond the last one, and limited by t_max.
  EXPECT_FALSE(grid.raycast({-1.0, 0.5 * r, 4 * r}, {1, 0, 0}, 10.0, t));
  EXPECT_FALSE(grid.raycast({6 * r, 0.5 * r, 0.5 * r}, {1, 0, 0}, 10.0, t));
  EXPECT_FALSE(grid.raycast({2 * r, 0.5 * r, 0.5 * r}, {1, 0, 0}, 1.9 * r, t));
  ASSERT_TRUE(grid.raycast({2 * r, 0.5 * r, 0.5 * r}, {1, 0, 0}, 2.0 * r, t));
  EXPECT_NEAR(t, 2 * r, 1e-12);
  // In the plane y = r of the top faces of cubes 0 and 1 (grazing exactly): the
  // closed cubes are touched along a face; the grid must report either that contact
  // (t = 1.0) or no contact with them, never a different distance.
  const bool touched = grid.raycast({-1.0, r, 0.5 * r}, {1, 0, 0}, 10.0, t);
  if (touched) {
    EXPECT_NEAR(t, 1.0, 1e-12);
  }
  // Same on the lower face y = 0, which is a grid boundary.
  const bool touched_low = grid.raycast({-1.0, 0.0, 0.5 * r}, {1, 0, 0}, 10.0, t);
  if (touched_low) {
    EXPECT_NEAR(t, 1.0, 1e-12);
  }
  RecordProperty("grazing_top_face_hit", touched ? "yes" : "no");
  RecordProperty("grazing_bottom_face_hit", touched_low ? "yes" : "no");
}

TEST(VoxelGridEdgeCases, LongEmptyStretchesAndDistanceCap) {
  // Voxels 600 voxels apart along x (free distances reach the 255 cap) and one
  // off-axis voxel; rays cross hundreds of free voxels in few skips.
  const double r = 0.1;
  const auto voxel = [&](int i, int j, int k) {
    return Aabb{Vector3d(i, j, k) * r, Vector3d(i + 1, j + 1, k + 1) * r};
  };
  const std::vector<Aabb> cubes{voxel(0, 0, 0), voxel(600, 20, 10), voxel(60, 5, 3)};
  const VoxelGrid grid(cubes, r);
  EXPECT_EQ(grid.size()[0], 601);
  EXPECT_EQ(grid.size()[1], 21);
  EXPECT_EQ(grid.size()[2], 11);
  EXPECT_EQ(grid.free_distance(0, 0, 0), 0);
  EXPECT_EQ(grid.free_distance(60, 5, 3), 0);
  EXPECT_EQ(grid.free_distance(100, 0, 0), 40);   // to (60, 5, 3)
  EXPECT_EQ(grid.free_distance(63, 0, 0), 5);     // max(3, 5, 3)
  EXPECT_EQ(grid.free_distance(330, 0, 0), 255);  // 270 voxels from both: capped
  EXPECT_EQ(grid.free_distance(590, 20, 10), 10);
  double t = -1;
  ASSERT_TRUE(grid.raycast({0.05, 0.05, 0.05 + 0.0}, {1, 0, 0}, 100.0, t));
  EXPECT_EQ(t, 0.0);  // starts inside voxel (0, 0, 0)
  ASSERT_TRUE(grid.raycast({0.15, 0.05, 0.05}, {-1, 0, 0}, 100.0, t));
  EXPECT_NEAR(t, 0.05, 1e-12);
  const Vector3d target = Vector3d(600.5, 20.5, 10.5) * r;
  const Vector3d o(0.15, 0.05, 0.05);
  const Vector3d d = (target - o).normalized();
  RayStats stats;
  expect_grid_ray(grid, cubes, o, d, 100.0, stats, "long");
  ASSERT_TRUE(grid.raycast(o, d, 100.0, t));
  EXPECT_GT(t, 59.0);
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> ux(-1.0, 61.0), uy(-0.5, 2.5), uz(-0.5, 1.5);
  for (int i = 0; i < 3000; ++i) {
    const Vector3d p(ux(rng), uy(rng), uz(rng));
    // Aim at one of the voxels with a small random miss so that hits are common.
    const Aabb& c = cubes[static_cast<std::size_t>(i) % cubes.size()];
    const Vector3d aim = 0.5 * (c.lo + c.hi) + 0.08 * Vector3d(n(rng), n(rng), n(rng));
    expect_grid_ray(grid, cubes, p, (aim - p).normalized(), 100.0, stats, "sparse");
  }
  EXPECT_GT(stats.hits, 600);
  EXPECT_GT(stats.misses, 300);
}

TEST(VoxelGridDistance, ChessboardTransformEqualsBruteForce) {
  std::mt19937 rng(21);
  const std::array<int, 3> size{13, 9, 7};
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(size[0] * size[1] * size[2]), 255);
  std::vector<Key> occupied;
  std::uniform_int_distribution<int> ux(0, size[0] - 1), uy(0, size[1] - 1), uz(0, size[2] - 1);
  for (int n = 0; n < 6; ++n) {
    const Key k{ux(rng), uy(rng), uz(rng)};
    occupied.push_back(k);
    cells[static_cast<std::size_t>((k[2] * size[1] + k[1]) * size[0] + k[0])] = 0;
  }
  chessboard_distance_transform(cells, size);
  int largest = 0;
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i) {
        int expected = 255;
        for (const Key& o : occupied) {
          expected = std::min(expected, std::max({std::abs(i - o[0]), std::abs(j - o[1]), std::abs(k - o[2])}));
        }
        ASSERT_EQ(cells[static_cast<std::size_t>((k * size[1] + j) * size[0] + i)], expected)
            << i << " " << j << " " << k;
        largest = std::max(largest, expected);
      }
  EXPECT_GE(largest, 4);
}

TEST(OctomapWorldRaycast, EqualsBruteForceIncludingBounds) {
  const SmallMap map = make_small_map(0.1, 5);
  const fs::path dir = temp_dir("world_rays");
  const Scenario s = load_scenario(write_small_scenario(dir, map, "[0.03, -0.02, 0.5]").string());
  const World world(s);
  const auto cubes = expected_cubes_from_file((dir / "maps" / "small.bt").string(), {0.03, -0.02, 0.5});
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> ux(-3.0, 4.0), uy(-2.0, 2.0), uz(-0.5, 2.0);
  std::normal_distribution<double> n(0.0, 1.0);
  int hits = 0, bounds = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d o(ux(rng), uy(rng), uz(rng));
    const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double max_range = i % 5 == 0 ? 0.5 : 50.0;
    const auto leaf = ref_first_hit(cubes, o, d, kInf);
    const double exit = ref_bounds_exit(s.bounds, o, d);
    const double first = std::min(leaf.value_or(kInf), exit);
    const auto got = world.raycast(o, d, max_range);
    if (first > max_range) {
      ASSERT_FALSE(got.has_value()) << o.transpose() << " d " << d.transpose();
      continue;
    }
    ASSERT_TRUE(got.has_value()) << o.transpose() << " d " << d.transpose();
    ASSERT_NEAR(*got, first, 1e-9) << o.transpose() << " d " << d.transpose();
    ++(leaf && *leaf <= exit ? hits : bounds);
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(bounds, 500);
}

// ---- Real data: geb079.bt ----

std::string geb079_path() { return std::string(AUTOTRANS_SOURCE_DIR) + "/../shared/data/geb079.bt"; }

TEST(Geb079, LoadsAndAgreesWithBruteForceScan) {
  const std::string path = geb079_path();
  if (!fs::is_regular_file(path)) {
    GTEST_SKIP() << "real OctoMap data not found at " << path
                 << " (expected ../shared/data/geb079.bt beside the project root)";
  }
  const fs::path dir = temp_dir("geb079");
  const fs::path file = dir / "geb079.yaml";
  {
    std::ofstream out(file);
    out << "format: autotrans-scenario/1\nname: geb079\n"
           "bounds: {min: [-9, -8.5, -1], max: [32, 8.5, 3.5]}\n"
           "start: {payload: [0, 0, 1]}\ngoal: {payload: [20, 0, 1]}\n"
           "obstacles:\n  - octomap: {file: \""
        << fs::absolute(path).lexically_normal().string() << "\"}\n";
  }
  const Scenario s = load_scenario(file.string());
  const World world(s);
  EXPECT_EQ(world.octomap_leaf_count(), 143729u);

  const auto cubes = expected_cubes_from_file(path, Vector3d::Zero());
  ASSERT_EQ(cubes.size(), 143729u);
  int off_grid = 0;
  Vector3d lo = cubes.front().lo, hi = cubes.front().hi;
  for (const Aabb& c : cubes) {
    lo = lo.cwiseMin(c.lo);
    hi = hi.cwiseMax(c.hi);
    const double voxels = (c.hi.x() - c.lo.x()) / 0.08;
    if (std::abs(voxels - std::round(voxels)) > 1e-4) ++off_grid;
  }
  EXPECT_EQ(off_grid, 0);
  // The README's bounds.
  EXPECT_NEAR(lo.x(), -8.0, 1e-4);
  EXPECT_NEAR(hi.x(), 30.96, 1e-4);
  EXPECT_NEAR(lo.y(), -7.52, 1e-4);
  EXPECT_NEAR(hi.y(), 7.44, 1e-4);
  EXPECT_NEAR(lo.z(), -0.32, 1e-4);
  EXPECT_NEAR(hi.z(), 2.80, 1e-4);

  std::mt19937 rng(79);
  std::uniform_real_distribution<double> ux(-8.5, 31.5), uy(-8.0, 8.0), uz(-0.5, 3.0), unit(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  int inside = 0, ray_hits = 0;
  for (int i = 0; i < 40; ++i) {
    Vector3d p(ux(rng), uy(rng), uz(rng));
    if (i % 4 == 0) {  // at a leaf, to meet interiors and surfaces
      const Aabb& c = cubes[static_cast<std::size_t>(rng()) % cubes.size()];
      p = 0.5 * (c.lo + c.hi) + 0.06 * Vector3d(unit(rng), unit(rng), unit(rng));
    }
    const double expected = ref_signed_distance(cubes, s.bounds, p);
    ASSERT_NEAR(world.signed_distance(p), expected, 1e-12) << p.transpose();
    if (expected < 0.0) ++inside;

    // Half the rays horizontal (d_z = 0, like a level depth camera's centre row).
    const Vector3d d = Vector3d(n(rng), n(rng), i % 2 == 0 ? 0.0 : n(rng)).normalized();
    const auto leaf = ref_first_hit(cubes, p, d, kInf);
    const double first = -ref_box_sd(p, s.bounds.min, s.bounds.max) <= 0.0
                             ? 0.0
                             : std::min(leaf.value_or(kInf), ref_bounds_exit(s.bounds, p, d));
    const auto got = world.raycast(p, d, 100.0);
    ASSERT_TRUE(got.has_value());
    ASSERT_NEAR(*got, first, 1e-9) << p.transpose() << " d " << d.transpose();
    if (leaf && *leaf == first && first > 0.0) ++ray_hits;

    if (i % 4 == 1) {
      const Vector3d q = p + 1.5 * Vector3d(unit(rng), unit(rng), unit(rng));
      double ref = std::min(-ref_box_sd(p, s.bounds.min, s.bounds.max), -ref_box_sd(q, s.bounds.min, s.bounds.max));
      for (const Aabb& c : cubes) {
        const Vector3d centre = 0.5 * (c.lo + c.hi), h = 0.5 * (c.hi - c.lo);
        ref = std::min(ref, geometry::box_segment_minimum(p - centre, q - centre, h).clearance);
      }
      ASSERT_NEAR(world.segment_clearance(p, q), ref, 1e-12) << p.transpose() << " -> " << q.transpose();
    }
  }
  EXPECT_GE(inside, 5);
  EXPECT_GE(ray_hits, 8);
}

// ---- Corrupt files ----

void expect_corrupt(const std::string& name, const std::string& bytes, const std::string& extension) {
  const fs::path dir = temp_dir("corrupt_" + name);
  const fs::path bt = dir / ("broken" + extension);
  {
    std::ofstream out(bt, std::ios::binary);
    out << bytes;
  }
  const fs::path file = dir / "scenario.yaml";
  {
    std::ofstream out(file);
    out << "format: autotrans-scenario/1\nname: corrupt\n"
           "bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n"
           "start: {payload: [0.5, 0.5, 0.5]}\ngoal: {payload: [0.5, 0.5, 0.5]}\n"
           "obstacles:\n  - octomap: {file: broken" << extension << "}\n";
  }
  const Scenario s = load_scenario(file.string());  // the file exists: loading is fine
  try {
    const World world(s);
    ADD_FAILURE() << name << ": expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "obstacles[0].octomap.file") << name;
    EXPECT_EQ(e.file(), bt.string()) << name;
    EXPECT_NE(std::string(e.what()).find("'obstacles[0].octomap.file'"), std::string::npos) << e.what();
  }
}

TEST(OctomapCorrupt, GarbageEmptyAndWrongKindGiveScenarioError) {
  std::string garbage = "this is not an octree\n";
  std::mt19937 rng(1);
  for (int i = 0; i < 500; ++i) garbage += static_cast<char>(rng() & 0xff);
  expect_corrupt("garbage", garbage, ".bt");
  expect_corrupt("empty", "", ".bt");
  expect_corrupt("garbage_ot", garbage, ".ot");
  // A valid .bt cut in half: the header is fine, the node data ends early.
  {
    octomap::OcTree tree = build_tree(make_small_map(0.1, 8));
    const fs::path whole = temp_dir("corrupt_source") / "whole.bt";
    ASSERT_TRUE(tree.writeBinary(whole.string()));
    std::ifstream in(whole, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 400u);  // header ~60 bytes, the rest node data
    expect_corrupt("truncated", bytes.substr(0, bytes.size() / 2), ".bt");
  }
  expect_corrupt("wrong_header", "# Octomap OcTree file\nid NoSuchTree\nsize 1\nres 0.1\ndata\n", ".ot");
}

}  // namespace
}  // namespace autotrans::scenario
