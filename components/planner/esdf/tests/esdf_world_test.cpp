// The ESDF of analytic scenes against World::signed_distance: error within the
// header's bound, exact signs at voxel centres.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "esdf_test_support.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;
using testing::resolved_error_bound;

// Non-overlapping solids at least h*sqrt(3) thick, clear of the walls.
std::vector<scenario::Obstacle> shapes_of(const std::string& kind) {
  if (kind == "box") {
    return {scenario::AxisAlignedBox{Vector3d(1.0, 1.0, 0.5), Vector3d(2.2, 1.6, 2.4)},
            scenario::AxisAlignedBox{Vector3d(3.43, 2.71, 1.17), Vector3d(3.71, 4.3, 1.49)}};
  }
  if (kind == "turned box") {
    return {scenario::TurnedBox{Vector3d(2.0, 2.0, 1.5), Vector3d(1.5, 0.4, 2.0), 30.0},
            scenario::TurnedBox{Vector3d(4.2, 3.3, 1.0), Vector3d(0.8, 0.9, 1.1), -71.0}};
  }
  if (kind == "cylinder") {
    return {scenario::Cylinder{Eigen::Vector2d(2.0, 2.0), 0.35, 0.4, 2.6},
            scenario::Cylinder{Eigen::Vector2d(4.1, 3.2), 0.8, 0.73, 1.91}};
  }
  return {scenario::Sphere{Vector3d(2.0, 2.0, 1.5), 0.6}, scenario::Sphere{Vector3d(4.3, 3.4, 1.1), 0.27}};
}

class EsdfAgainstWorld : public ::testing::TestWithParam<const char*> {};

TEST_P(EsdfAgainstWorld, ErrorWithinResolvedGeometryBound) {
  const scenario::World world = testing::room_world(shapes_of(GetParam()));
  for (double h : {0.1, 0.07}) {
    const Esdf esdf(world, Vector3d(-1.0, -1.0, -1.0), Vector3d(7.0, 6.0, 4.0), {h, 5.0});
    // Sample the box of voxel centres: inside the bounds and the one-voxel rim of solid.
    const testing::Comparison c = testing::compare_with_world(
        esdf, world, esdf.voxel_center(0, 0, 0),
        esdf.voxel_center(esdf.size().x() - 1, esdf.size().y() - 1, esdf.size().z() - 1), 20000, 3);
    EXPECT_LE(c.max_error, resolved_error_bound(h)) << GetParam() << " h " << h;
    // A looser check on the typical error, which is well below the worst case.
    EXPECT_LE(c.mean_error, 0.5 * h) << GetParam() << " h " << h;
    std::printf("%s h=%.2f: max |esdf - sd| = %.4f m, mean %.4f m, bound %.4f m\n", GetParam(), h,
                c.max_error, c.mean_error, resolved_error_bound(h));
  }
}

// The slope of the field between random point pairs of the scene, near the solids: within
// Esdf::kLipschitzBound, while the exact distance it approximates stays 1-Lipschitz. The
// planner's sphere tracing and bubble arguments assume slope 1, which holds only for the
// exact distance (kinodynamic_astar.hpp, trajectory_cost.hpp).
TEST_P(EsdfAgainstWorld, SlopeWithinLipschitzBound) {
  const scenario::World world = testing::room_world(shapes_of(GetParam()));
  const double h = 0.1;
  const Esdf esdf(world, Vector3d(-1.0, -1.0, -1.0), Vector3d(7.0, 6.0, 4.0), {h, 5.0});
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> x(-0.2, 6.2), y(-0.2, 5.2), z(-0.2, 3.2), unit(-1.0, 1.0);
  double steepest = 0.0, steepest_exact = 0.0;
  int pairs = 0;
  while (pairs < 40000) {
    const Vector3d p(x(rng), y(rng), z(rng));
    if (std::abs(world.signed_distance(p)) > 0.5) continue;  // where clearance is decided
    const double length = (pairs % 3 == 0) ? 1e-4 : (pairs % 3 == 1) ? 0.05 : 0.5;
    const Vector3d q = p + length * Vector3d(unit(rng), unit(rng), unit(rng));
    const double separation = (p - q).norm();
    if (separation == 0.0) continue;
    steepest = std::max(steepest, std::abs(esdf.distance(p) - esdf.distance(q)) / separation);
    steepest_exact = std::max(
        steepest_exact, std::abs(world.signed_distance(p) - world.signed_distance(q)) / separation);
    ++pairs;
  }
  EXPECT_LE(steepest, Esdf::kLipschitzBound) << GetParam();
  EXPECT_GT(steepest, 1.1) << GetParam();  // measured 1.23-1.32: steeper than 1 in scenes too
  EXPECT_LE(steepest_exact, 1.0 + 1e-6) << GetParam();
  std::printf("%s h=%.2f: steepest slope esdf %.4f, exact %.4f (bound %.4f)\n", GetParam(), h,
              steepest, steepest_exact, Esdf::kLipschitzBound);
}

TEST_P(EsdfAgainstWorld, OccupiedExactlyWhereVoxelCentresAreInsideSolids) {
  const scenario::World world = testing::room_world(shapes_of(GetParam()));
  const Esdf esdf(world, Vector3d(-1.0, -1.0, -1.0), Vector3d(7.0, 6.0, 4.0), {0.1, 5.0});
  int checked = 0;
  for (int k = 0; k < esdf.size().z(); ++k)
    for (int j = 0; j < esdf.size().y(); ++j)
      for (int i = 0; i < esdf.size().x(); ++i) {
        const double sd = world.signed_distance(esdf.voxel_center(i, j, k));
        if (std::abs(sd) < 1e-9) continue;
        ASSERT_EQ(esdf.occupied(i, j, k), sd < 0.0) << GetParam() << " voxel " << i << "," << j << "," << k;
        // Half-voxel convention: |value| >= h/2 at every centre.
        ASSERT_GE(std::abs(esdf.voxel_value(i, j, k)), 0.05 - 1e-6);
        ++checked;
      }
  EXPECT_GT(checked, 60 * 50 * 30);
}

INSTANTIATE_TEST_SUITE_P(Shapes, EsdfAgainstWorld,
                         ::testing::Values("box", "turned box", "cylinder", "sphere"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), ' ', '_');
                           return name;
                         });

TEST(EsdfRegion, GridOnGlobalLatticeCoversClippedRegion) {
  const scenario::World world = testing::room_world({});
  const Esdf esdf(world, Vector3d(1.23, -3.0, -3.0), Vector3d(2.0, 1.0, 9.0), {0.1, 2.0});
  // Clipped to bounds +- one voxel: y from -0.1, z up to 3.1; corners on multiples of h.
  const Vector3d first = esdf.voxel_center(0, 0, 0);
  const Vector3d last = esdf.voxel_center(esdf.size().x() - 1, esdf.size().y() - 1, esdf.size().z() - 1);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(esdf.origin()[a] / 0.1, std::round(esdf.origin()[a] / 0.1), 1e-9);
  }
  EXPECT_LE(first.x(), 1.23);
  EXPECT_GT(first.x(), 1.23 - 0.1);
  EXPECT_LE(first.y(), -0.1);
  EXPECT_LE(first.z(), -0.1);
  EXPECT_GE(last.x(), 2.0);
  EXPECT_GE(last.z(), 3.1);
  EXPECT_LT(last.z(), 3.2);
  // The floor below z = 0 is solid and shows as negative values.
  EXPECT_LT(esdf.distance(Vector3d(1.5, 0.5, -0.05)), 0.0);
  // A free centre 0.6 m from the nearest solid centres (z = -0.05, y = -0.05): 0.6 - h/2.
  EXPECT_NEAR(esdf.distance(Vector3d(1.55, 0.55, 0.55)), 0.55, 1e-6);
  EXPECT_THROW(Esdf(world, Vector3d(10.0, 0.0, 0.0), Vector3d(11.0, 1.0, 1.0), {0.1, 2.0}), std::invalid_argument);
  EXPECT_THROW(Esdf(world, Vector3d(1.0, 0.0, 0.0), Vector3d(0.0, 1.0, 1.0), {0.1, 2.0}), std::invalid_argument);
  EXPECT_THROW(Esdf(world, Vector3d(0.0, 0.0, 0.0), Vector3d(1.0, 1.0, 1.0), {0.0, 2.0}), std::invalid_argument);
}

// Bounds whose faces fall on voxel centres (3.45 = 34.5 h) or anywhere else: the field
// built over exactly the bounds (what the planner does) sees every face, within the
// header's error bound of the exact distance. It read +0.5 m at the 3.45 m face when the
// grid ended at that centre, which is inside the bounds and free.
TEST(EsdfRegion, BoundsFacesShowWhereverTheyFallOnTheLattice) {
  for (const double face : {3.45, 3.4, 3.43, 3.5}) {
    scenario::Scenario s;
    s.name = "faces";
    s.bounds = {Vector3d(-1.05, -face, 0.0), Vector3d(7.0 + face, face, 2.45)};
    s.start.payload = Vector3d(0.0, 0.0, 1.0);
    s.goal.payload = Vector3d(5.0, 0.0, 1.0);
    const scenario::World world(s);
    const Esdf esdf(world, s.bounds.min, s.bounds.max, {0.1, 3.0});
    const double bound = resolved_error_bound(0.1);
    for (const Vector3d& p : {Vector3d(3.0, face - 0.2, 1.2), Vector3d(3.0, -face + 0.2, 1.2), Vector3d(6.9 + face, 0.3, 1.2),
                              Vector3d(-0.85, 0.3, 1.2), Vector3d(3.0, 0.3, 2.3), Vector3d(3.0, face, 1.2)}) {
      EXPECT_NEAR(esdf.distance(p), world.signed_distance(p), bound) << "face " << face << " at " << p.transpose();
    }
    EXPECT_LE(esdf.distance(Vector3d(3.0, face + 0.1, 1.2)), 0.0) << face;  // beyond the face: solid
  }
}

}  // namespace
}  // namespace autotrans::planner
