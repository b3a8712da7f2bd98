// The front end on the geb079 laser scan (real data, /work/shared/data/README.md): along
// the main corridor and from the corridor through a door into the north room, on a local
// ESDF as the planner builds it; the paths are re-checked densely against the exact leaf
// cubes. Skipped when the shared data folder is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/scenario/world.hpp"
#include "world_recheck.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

TEST(Geb079Search, CorridorAndDoorPathsStayClearOfTheScan) {
  const std::string file = AUTOTRANS_SOURCE_DIR "/../shared/data/geb079.bt";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no " << file << " (shared data absent)";
  scenario::Scenario s;
  s.name = "geb079";
  s.bounds = {Vector3d(-8.0, -7.52, -0.32), Vector3d(30.96, 7.44, 2.80)};  // README figures
  s.obstacles = {scenario::OctomapFile{file, Vector3d::Zero()}};
  const scenario::World world(std::move(s));
  // Start and goal points checked free (hanging system clear by >= 0.3 m) with World.
  struct Trip {
    const char* name;
    Vector3d start, goal;
  };
  const Trip trips[] = {{"corridor 15 m", {-5.25, -0.05, 0.9}, {9.75, -0.05, 0.9}},
                        {"door to north room", {-3.0, -0.1, 0.9}, {-5.5, 4.5, 0.9}}};
  const Esdf esdf(world, Vector3d(-8.0, -3.0, -0.32), Vector3d(12.0, 7.44, 2.80), EsdfParams{});
  KinodynamicAstarParams p = test::planner_like_params(world.scenario(), 3);
  KinodynamicAstar search(p);
  for (const Trip& trip : trips) {
    const KinodynamicAstarResult result = search.search(trip.start, Vector3d::Zero(), trip.goal, esdf);
    ASSERT_TRUE(result.ok()) << trip.name << ": " << result.message;
    const CubicSegment& last = result.path.segments.back();
    EXPECT_LT((last.position(last.duration) - trip.goal).norm(), 1e-9) << trip.name;
    const double clearance = test::dense_segment_clearance(result.path, world, p);
    std::printf("geb079 %s: %d expansions, %.2f s path, exact clearance %.4f m\n", trip.name,
                result.expansions, result.path.duration(), clearance);
    // margin 0.1 - check_spacing / 2 - the ESDF's error (0.14 m measured on this map): only
    // contact-freedom is asserted.
    EXPECT_GT(clearance, 0.0) << trip.name;
  }
}

}  // namespace
}  // namespace autotrans::planner
