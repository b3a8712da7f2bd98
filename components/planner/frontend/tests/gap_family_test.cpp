// The front end on a generated "gap" scenario (planning benchmark family, ESDF as in the
// planner, limits at 0.95 of the scenario's): the quasi-static search finds a path through
// the slot whose segments a dense exact re-check confirms clear, but it gets the cable
// through only by changing its direction instantly at a joint, which sweeps the cable
// through the wall; with check_joint_swing that path is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/planner/scenario_families.hpp"
#include "autotrans/scenario/world.hpp"
#include "world_recheck.hpp"

namespace autotrans::planner {
namespace {

// Smallest exact clearance of quadrotor sphere and cable while the cable turns about the
// payload at each joint from the incoming to the outgoing direction (200 steps), m.
double joint_swing_clearance(const KinodynamicPath& path, const scenario::World& world,
                             const KinodynamicAstarParams& p) {
  double worst = 1e9;
  for (std::size_t i = 1; i < path.segments.size(); ++i) {
    const CubicSegment& before = path.segments[i - 1];
    const CubicSegment& after = path.segments[i];
    const Eigen::Vector3d a = cable_direction(before.acceleration(before.duration), p.gravity);
    const Eigen::Vector3d b = cable_direction(after.acceleration(0.0), p.gravity);
    for (int k = 0; k <= 200; ++k) {
      const Eigen::Vector3d rho = (a + (b - a) * (k / 200.0)).normalized();
      const Eigen::Vector3d x_l = after.start_position, x_q = x_l - p.cable_length * rho;
      worst = std::min({worst, world.signed_distance(x_q) - p.quadrotor_radius, world.segment_clearance(x_l, x_q)});
    }
  }
  return worst;
}

TEST(GapFamily, QuasiStaticPathCrossesTheWallOnlyThroughACableJumpAtAJoint) {
  const scenario::Scenario problem = generate_scenario(ScenarioFamily::kGap, 1, 0);
  const scenario::World world(problem);
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, EsdfParams{});
  const KinodynamicAstarParams p = test::planner_like_params(problem, 5);  // the fallback grid
  KinodynamicAstar search(p);
  const KinodynamicAstarResult result =
      search.search(problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload, esdf);
  ASSERT_TRUE(result.ok()) << result.message;
  const CubicSegment& last = result.path.segments.back();
  EXPECT_LT((last.position(last.duration) - problem.goal.payload).norm(), 1e-9);
  // Every segment is clear by the margin minus half the sample spacing minus the ESDF error
  // (measured 0.15 m here; the ESDF bound allows 0.21 m, so only contact is asserted).
  const double segments = test::dense_segment_clearance(result.path, world, p);
  const double joints = joint_swing_clearance(result.path, world, p);
  std::printf("gap-1-0: %d expansions, segments clear by %.4f m, joint swing %.4f m\n",
              result.expansions, segments, joints);
  EXPECT_GT(segments, 0.0);
  // ... but the cable swung between two primitives cuts 0.2 m or more into the wall.
  EXPECT_LT(joints, -0.2);

  KinodynamicAstarParams swept = p;
  swept.check_joint_swing = true;
  swept.max_expansions = 15000;  // the unswept search above needs about 14900
  KinodynamicAstar honest(swept);
  const KinodynamicAstarResult refused =
      honest.search(problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload, esdf);
  EXPECT_EQ(refused.status, SearchStatus::kNoPathFound);
  EXPECT_EQ(refused.expansions, swept.max_expansions);
}

}  // namespace
}  // namespace autotrans::planner
