// Queries: gradient vs finite differences, the half-voxel convention on known grids,
// the plain-grid constructor, the outside-the-grid extension, clamping, thin solids.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "autotrans/planner/esdf.hpp"
#include "esdf_test_support.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

OccupancyGrid random_grid(const Vector3i& size, double density, unsigned seed) {
  OccupancyGrid grid;
  grid.reset(Vector3d(-0.4, 0.25, 1.0), 0.2, size);
  std::mt19937 rng(seed);
  std::bernoulli_distribution occupied(density);
  for (auto& flag : grid.occupied) flag = occupied(rng) ? 1 : 0;
  return grid;
}

TEST(EsdfQuery, GradientEqualsCentralFiniteDifferences) {
  const OccupancyGrid grid = random_grid(Vector3i(9, 7, 6), 0.15, 5);
  const Esdf esdf(grid, {0.2, 3.0});
  std::mt19937 rng(9);
  // Inside the grid and up to 0.5 m beyond it (the conservative extension).
  std::uniform_real_distribution<double> x(-0.9, 1.8), y(-0.25, 2.15), z(0.5, 2.7);
  const double step = 1e-6;
  int checked = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vector3d p(x(rng), y(rng), z(rng));
    // Stay off cell faces and the box of centres, where the interpolant has kinks.
    const Vector3d u = (p - esdf.voxel_center(0, 0, 0)) / 0.2;
    const Vector3d fraction = u.array() - u.array().floor();
    if ((fraction.array() < 1e-4).any() || (fraction.array() > 1.0 - 1e-4).any()) continue;
    Vector3d gradient;
    const double value = esdf.distance(p, gradient);
    ASSERT_EQ(value, esdf.distance(p));
    for (int a = 0; a < 3; ++a) {
      Vector3d e = Vector3d::Zero();
      e[a] = step;
      const double difference = (esdf.distance(p + e) - esdf.distance(p - e)) / (2.0 * step);
      ASSERT_NEAR(gradient[a], difference, 1e-6 * std::max(1.0, std::abs(difference))) << "axis " << a;
    }
    ++checked;
  }
  EXPECT_GT(checked, 2500);
}

TEST(EsdfQuery, ValuesAtCentresFollowTheHalfVoxelConvention) {
  OccupancyGrid grid;
  grid.reset(Vector3d(1.0, 2.0, 3.0), 0.1, Vector3i(7, 7, 7));
  grid.occupied[grid.index(3, 3, 3)] = 1;
  grid.occupied[grid.index(3, 4, 3)] = 1;
  const Esdf esdf(grid, {0.1, 10.0});
  const double h = 0.1;
  EXPECT_NEAR(esdf.voxel_value(4, 3, 3), h - h / 2, 1e-6);                     // face neighbour
  EXPECT_NEAR(esdf.voxel_value(4, 5, 3), std::sqrt(2.0) * h - h / 2, 1e-6);    // edge neighbour of (3,4,3)
  EXPECT_NEAR(esdf.voxel_value(5, 5, 5), 3.0 * h - h / 2, 1e-6);               // (2, 1, 2) from (3,4,3)
  EXPECT_NEAR(esdf.voxel_value(3, 3, 3), -(h - h / 2), 1e-6);                  // occupied, free face neighbour
  // Halfway between occupied (3,3,3) and free (2,3,3) centres the value crosses zero.
  EXPECT_NEAR(esdf.distance(esdf.voxel_center(3, 3, 3) - Vector3d(h / 2, 0, 0)), 0.0, 1e-6);
  // Continuous across cells: the centre value of a voxel is the interpolant there.
  EXPECT_NEAR(esdf.distance(esdf.voxel_center(5, 5, 5)), 3.0 * h - h / 2, 1e-6);
}

TEST(EsdfQuery, PlainGridConstructorMatchesWorldConstructor) {
  const scenario::World world = testing::room_world(
      {scenario::Cylinder{Eigen::Vector2d(2.0, 2.0), 0.5, 0.0, 2.0}, scenario::Sphere{Vector3d(4.0, 3.0, 1.5), 0.5}});
  const Esdf from_world(world, Vector3d(1.0, 1.0, 0.0), Vector3d(5.0, 4.0, 3.0), {0.1, 2.0});
  OccupancyGrid grid;
  grid.reset(from_world.origin(), from_world.resolution(), from_world.size());
  WorldOccupancy(world).rasterize(grid);
  const Esdf from_grid(grid, {0.1, 2.0});
  ASSERT_EQ(from_grid.size(), from_world.size());
  std::size_t occupied = 0;
  for (int k = 0; k < grid.size.z(); ++k)
    for (int j = 0; j < grid.size.y(); ++j)
      for (int i = 0; i < grid.size.x(); ++i) {
        ASSERT_EQ(from_grid.occupied(i, j, k), grid.occupied[grid.index(i, j, k)] != 0);
        ASSERT_EQ(from_grid.voxel_value(i, j, k), from_world.voxel_value(i, j, k));
        occupied += grid.occupied[grid.index(i, j, k)];
      }
  EXPECT_GT(occupied, 1000u);
}

TEST(EsdfQuery, RandomGridOccupancyIsTheSignOfTheValues) {
  for (double density : {0.0, 0.3, 1.0}) {
    const OccupancyGrid grid = random_grid(Vector3i(6, 5, 4), density, 21);
    const Esdf esdf(grid, {0.2, 1.5});
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 6; ++i) {
          const bool occupied = grid.occupied[grid.index(i, j, k)] != 0;
          ASSERT_EQ(esdf.occupied(i, j, k), occupied);
          if (density == 0.0) {
            ASSERT_EQ(esdf.voxel_value(i, j, k), 1.5f);  // no solid: +max_distance
          } else if (density == 1.0) {
            ASSERT_EQ(esdf.voxel_value(i, j, k), -1.5f);  // no free voxel: -max_distance
          }
        }
  }
}

TEST(EsdfQuery, OutsideTheGridIsTheNearestBoxPointValueMinusTheOffset) {
  const OccupancyGrid grid = random_grid(Vector3i(5, 5, 5), 0.2, 3);
  const Esdf esdf(grid, {0.2, 3.0});
  const Vector3d corner = esdf.voxel_center(4, 4, 4);
  const Vector3d outside = corner + Vector3d(0.3, -0.1, 0.4);  // beyond x and z, inside in y
  const Vector3d nearest(corner.x(), outside.y(), corner.z());
  EXPECT_NEAR(esdf.distance(outside), esdf.distance(nearest) - 0.5, 1e-12);
  Vector3d gradient;
  esdf.distance(outside, gradient);
  Vector3d inner_gradient;
  esdf.distance(nearest, inner_gradient);
  EXPECT_NEAR(gradient.x(), -0.6, 1e-12);
  EXPECT_NEAR(gradient.y(), inner_gradient.y(), 1e-12);
  EXPECT_NEAR(gradient.z(), -0.8, 1e-12);
}

TEST(EsdfQuery, ThinWallStaysWatertight) {
  // A 0.03 m wall between voxel centres (h = 0.1): the middle rule keeps it solid.
  const scenario::World world =
      testing::room_world({scenario::AxisAlignedBox{Vector3d(2.51, 0.0, 0.0), Vector3d(2.54, 5.0, 3.0)}});
  const Esdf esdf(world, Vector3d(1.5, 0.0, 0.0), Vector3d(3.5, 5.0, 3.0), {0.1, 2.0});
  const int i = static_cast<int>(std::floor((2.525 - esdf.origin().x()) / 0.1));
  for (int k = 0; k < esdf.size().z(); ++k)
    for (int j = 0; j < esdf.size().y(); ++j) ASSERT_TRUE(esdf.occupied(i, j, k)) << j << "," << k;
  EXPECT_TRUE(!esdf.occupied(i - 1, 20, 10) && !esdf.occupied(i + 1, 20, 10));
}

TEST(EsdfQuery, InvalidParametersAndGridsThrow) {
  OccupancyGrid grid = random_grid(Vector3i(3, 3, 3), 0.3, 1);
  EXPECT_THROW(Esdf(grid, {0.1, 0.0}), std::invalid_argument);
  EXPECT_THROW(Esdf(grid, {0.1, std::nan("")}), std::invalid_argument);
  grid.occupied.pop_back();
  EXPECT_THROW(Esdf(grid, {0.1, 1.0}), std::invalid_argument);
  OccupancyGrid flat;
  flat.reset(Vector3d::Zero(), 0.1, Vector3i(4, 1, 4));
  EXPECT_THROW(Esdf(flat, {0.1, 1.0}), std::invalid_argument);
  EXPECT_THROW(EsdfParams({-0.1, 1.0}).validate(), std::invalid_argument);
}

// Esdf::kLipschitzBound (1 + sqrt(3)) bounds the slope between any two points: random
// pairs up to 1 m apart inside and around a random grid (also outside its box of centres),
// plus pairs 1e-4 m apart where the interpolant is steepest.
TEST(EsdfQuery, LipschitzBoundHoldsEverywhere) {
  const OccupancyGrid grid = random_grid(Vector3i(12, 9, 7), 0.3, 41);
  const Esdf esdf(grid, EsdfParams{0.2, 3.0});
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> x(-1.2, 2.8), y(-0.8, 2.9), z(0.0, 3.2), unit(-1.0, 1.0);
  double steepest = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const Vector3d p(x(rng), y(rng), z(rng));
    const double length = (k % 2 == 0) ? 1e-4 : 1.0;
    const Vector3d q = p + length * Vector3d(unit(rng), unit(rng), unit(rng));
    const double distance = (p - q).norm();
    if (distance == 0.0) continue;
    steepest = std::max(steepest, std::abs(esdf.distance(p) - esdf.distance(q)) / distance);
  }
  EXPECT_LE(steepest, Esdf::kLipschitzBound);
  EXPECT_GT(steepest, 1.0);  // the bound is not vacuous: the interpolant is steeper than 1
  std::printf("steepest measured slope %.4f (bound %.4f)\n", steepest, Esdf::kLipschitzBound);
}

}  // namespace
}  // namespace autotrans::planner
