#include <gtest/gtest.h>

#include "autotrans/planner/scenario_families.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

TEST(ScenarioFamilies, SameSeedSameScenarioAndFilesRoundTrip) {
  for (ScenarioFamily family : {ScenarioFamily::kSquares, ScenarioFamily::kGap, ScenarioFamily::kClutter,
                                ScenarioFamily::kFloating}) {
    const scenario::Scenario a = generate_scenario(family, 7, 3), b = generate_scenario(family, 7, 3);
    EXPECT_EQ(a, b) << family_name(family);
    EXPECT_NE(a, generate_scenario(family, 7, 4)) << family_name(family);
    const std::string path = ::testing::TempDir() + "/" + a.name + ".yaml";
    scenario::save_scenario(a, path);
    scenario::Scenario back = scenario::load_scenario(path);
    EXPECT_EQ(back, a) << family_name(family);
  }
}

TEST(ScenarioFamilies, StartAndGoalKeepTheHangingSystemClear) {
  for (ScenarioFamily family : {ScenarioFamily::kSquares, ScenarioFamily::kGap, ScenarioFamily::kClutter,
                                ScenarioFamily::kFloating}) {
    for (int index = 0; index < 20; ++index) {
      const scenario::Scenario s = generate_scenario(family, 1, index);
      const scenario::World world(s);
      for (const Vector3d& payload : {s.start.payload, s.goal.payload}) {
        EXPECT_GE(world.signed_distance(payload), 0.12 + 0.3);
        EXPECT_GE(world.signed_distance(payload + Vector3d(0, 0, 0.668)), 0.18 + 0.3);
      }
    }
  }
}

TEST(ScenarioFamilies, SquaresHaveTwelveCubes) {
  const scenario::Scenario s = generate_scenario(ScenarioFamily::kSquares, 1, 0);
  ASSERT_EQ(s.obstacles.size(), 12u);
  for (const scenario::Obstacle& obstacle : s.obstacles) {
    const auto* box = std::get_if<scenario::AxisAlignedBox>(&obstacle);
    ASSERT_NE(box, nullptr);
    const Vector3d size = box->max - box->min;
    EXPECT_NEAR(size.x(), size.y(), 1e-12);
    EXPECT_NEAR(size.x(), size.z(), 1e-12);
  }
}

// The slot is lower than the hanging system (0.968 m), so hanging straight down it
// cannot pass: some point of the upright system at the wall is inside a solid for
// every height, while the slot itself is free.
TEST(ScenarioFamilies, GapSlotIsTooLowToPassUpright) {
  for (int index = 0; index < 20; ++index) {
    const scenario::Scenario s = generate_scenario(ScenarioFamily::kGap, 1, index);
    ASSERT_EQ(s.obstacles.size(), 4u);
    EXPECT_EQ(s.limits.a_max, 10.0);
    const auto& below = std::get<scenario::AxisAlignedBox>(s.obstacles[0]);
    const auto& above = std::get<scenario::AxisAlignedBox>(s.obstacles[1]);
    const double slot_height = above.min.z() - below.max.z();
    EXPECT_LT(slot_height, 0.12 + 0.668 + 0.18);
    EXPECT_GT(slot_height, 2 * 0.18);
    const auto& left = std::get<scenario::AxisAlignedBox>(s.obstacles[2]);
    const auto& right = std::get<scenario::AxisAlignedBox>(s.obstacles[3]);
    const scenario::World world(s);
    const double wall_x = 0.5 * (below.min.x() + below.max.x());
    const double slot_y = 0.5 * (left.max.y() + right.min.y());
    EXPECT_GT(world.signed_distance(Vector3d(wall_x, slot_y, 0.5 * (below.max.z() + above.min.z()))), 0.1);
    for (double z = 0.2; z < 3.0; z += 0.01) {
      const Vector3d payload(wall_x, slot_y, z), quadrotor(wall_x, slot_y, z + 0.668);
      const bool clear = world.signed_distance(payload) >= 0.12 && world.signed_distance(quadrotor) >= 0.18 &&
                         world.segment_clearance(payload, quadrotor) >= 0.0;
      EXPECT_FALSE(clear) << s.name << " passes upright at z = " << z;
    }
  }
}

TEST(ScenarioFamilies, ClutterDensityGivesTheTrunkCount) {
  FamilyOptions options;
  options.clutter_density = 0.2;
  const scenario::Scenario s = generate_scenario(ScenarioFamily::kClutter, 1, 0, options);
  int trunks = 0;
  for (const scenario::Obstacle& obstacle : s.obstacles) trunks += std::holds_alternative<scenario::Cylinder>(obstacle);
  EXPECT_EQ(trunks, static_cast<int>(std::lround(0.2 * (20.0 - 3.0) * 8.0)));
  EXPECT_THROW(family_from_name("forest"), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
