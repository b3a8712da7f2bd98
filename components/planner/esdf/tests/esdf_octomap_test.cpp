// OctoMap scenarios: a generated tree (always) and the geb079 laser map (when the
// shared data is present).
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "esdf_test_support.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

TEST(EsdfOctomap, GeneratedTreeAgreesWithWorld) {
  // A 0.4 m wall and a 0.3 m cube of 0.1 m leaves, shifted off the ESDF lattice.
  octomap::OcTree tree(0.1);
  const auto occupy = [&](const Vector3d& lo, const Vector3d& hi) {
    for (double x = lo.x() + 0.05; x < hi.x(); x += 0.1)
      for (double y = lo.y() + 0.05; y < hi.y(); y += 0.1)
        for (double z = lo.z() + 0.05; z < hi.z(); z += 0.1) tree.updateNode(octomap::point3d(x, y, z), true);
  };
  occupy(Vector3d(2.0, 0.5, 0.0), Vector3d(2.4, 4.5, 2.5));
  occupy(Vector3d(4.0, 2.0, 1.0), Vector3d(4.3, 2.3, 1.3));
  const std::string file = (std::filesystem::temp_directory_path() /
                            ("esdf_octomap_test_" + std::to_string(::getpid()) + ".bt")).string();
  ASSERT_TRUE(tree.writeBinary(file));
  const scenario::World world =
      testing::room_world({scenario::OctomapFile{file, Vector3d(0.013, -0.021, 0.037)}});
  const WorldOccupancy solids(world);  // reads the file again
  std::filesystem::remove(file);
  EXPECT_EQ(solids.leaf_count(), world.octomap_leaf_count());
  EXPECT_GT(solids.leaf_count(), 0u);
  for (double h : {0.1, 0.15}) {
    const Esdf esdf(solids, Vector3d(-1.0, -1.0, -1.0), Vector3d(7.0, 6.0, 4.0), {h, 5.0});
    const testing::Comparison c = testing::compare_with_world(
        esdf, world, esdf.voxel_center(0, 0, 0),
        esdf.voxel_center(esdf.size().x() - 1, esdf.size().y() - 1, esdf.size().z() - 1), 20000, 4);
    EXPECT_LE(c.max_error, testing::resolved_error_bound(h)) << "h " << h;
    EXPECT_LE(c.mean_error, 0.5 * h) << "h " << h;
    std::printf("octomap h=%.2f: max |esdf - sd| = %.4f m, mean %.4f m, bound %.4f m\n", h, c.max_error,
                c.mean_error, testing::resolved_error_bound(h));
  }
}

TEST(EsdfOctomap, Geb079Region) {
  const std::string file = AUTOTRANS_SOURCE_DIR "/../shared/data/geb079.bt";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (shared data absent)";
  scenario::Scenario s;
  s.name = "geb079";
  s.bounds = {Vector3d(-8.0, -7.6, -0.4), Vector3d(31.0, 7.5, 2.9)};
  s.start.payload = Vector3d(0.0, 0.0, 1.0);
  s.goal.payload = Vector3d(5.0, 0.0, 1.0);
  s.obstacles = {scenario::OctomapFile{file, Vector3d::Zero()}};
  const scenario::World world(std::move(s));
  const WorldOccupancy solids(world);
  ASSERT_EQ(solids.leaf_count(), world.octomap_leaf_count());
  EXPECT_EQ(solids.leaf_count(), 143729u);  // occupied leaves, /work/shared/data/README.md

  // A 10 m x 8 m x 3 m region whose ends lie on voxel faces: L / h + 2 centres cover it.
  const Vector3d lo(0.0, -4.0, -0.3), hi(10.0, 4.0, 2.7);
  const double h = 0.1;
  const Esdf esdf(solids, lo, hi, {h, 3.0});
  EXPECT_EQ(esdf.size(), Eigen::Vector3i(102, 82, 32));

  // Centre sampling: a centre inside a leaf is occupied; the middle rule for the 0.08 m
  // leaves moves occupied centres at most sqrt(3) (h - 0.08)/2 outside them.
  const double widening = std::sqrt(3.0) * (h - 0.08) / 2.0 + 1e-9;
  std::size_t occupied = 0;
  for (int k = 0; k < esdf.size().z(); ++k)
    for (int j = 0; j < esdf.size().y(); ++j)
      for (int i = 0; i < esdf.size().x(); ++i) {
        const double sd = world.signed_distance(esdf.voxel_center(i, j, k));
        if (sd < -1e-9) ASSERT_TRUE(esdf.occupied(i, j, k)) << i << "," << j << "," << k;
        if (sd > widening) ASSERT_FALSE(esdf.occupied(i, j, k)) << i << "," << j << "," << k;
        occupied += esdf.occupied(i, j, k);
      }
  EXPECT_GT(occupied, 10000u);

  // Points 0.5 m inside the region whose nearest solid is within 0.5 m, so in the grid.
  const Vector3d inset = Vector3d::Constant(0.5);
  const testing::Comparison c = testing::compare_with_world(esdf, world, lo + inset, hi - inset, 20000, 5, 0.5);
  std::printf("geb079 h=0.10: max |esdf - sd| = %.4f m, mean %.4f m over %d points, bound %.4f m\n", c.max_error,
              c.mean_error, c.samples, testing::resolved_error_bound(h) + widening);
  EXPECT_GT(c.samples, 5000);
  EXPECT_LE(c.max_error, testing::resolved_error_bound(h) + widening);
  EXPECT_LE(c.mean_error, 0.5 * h);
}

}  // namespace
}  // namespace autotrans::planner
