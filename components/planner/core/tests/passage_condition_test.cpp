// The passage condition (passage_condition.hpp): the lean bound against brute force, wall
// and window detection on hand-built walls (axis-aligned and turned), the verdict on the
// vehicle of config/vehicle.yaml. (That the planner and the check agree on the scenes it
// rejects: passage_planner_test.cpp, label "slow".)
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "autotrans/planner/passage_condition.hpp"

namespace autotrans::planner {
namespace {

const std::string kSource = AUTOTRANS_SOURCE_DIR;
constexpr double kPi = std::numbers::pi;

// ---- 1. Largest lean -------------------------------------------------------------------

// The largest angle from +z of a + g e_z over samples of the set |a| <= A, a_z + g >= tau:
// a third in the ball, a third on its sphere, a third on the cut plane (the maximum is on
// the boundary: every ray from the origin keeps its angle, so sampling the boundary densely
// is what makes 1e-3 rad reachable with 200k samples when the cut circle binds).
double brute_force_lean(double A, double tau, double g, int samples) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> cube(-1.0, 1.0);
  std::normal_distribution<double> normal;
  double best = 0.0;
  for (int k = 0; k < samples; ++k) {
    Eigen::Vector3d a;
    if (k % 3 == 0) {
      do a = Eigen::Vector3d(cube(rng), cube(rng), cube(rng)); while (a.norm() > 1.0);
      a *= A;
    } else if (k % 3 == 1) {
      a = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized() * A;
    } else {
      a = Eigen::Vector3d(A * cube(rng), A * cube(rng), tau - g);
    }
    if (a.norm() > A * (1 + 1e-12) || a.z() + g < tau - 1e-12) continue;
    const Eigen::Vector3d w = a + g * Eigen::Vector3d::UnitZ();
    best = std::max(best, std::atan2(w.head<2>().norm(), w.z()));
  }
  return best;
}

TEST(PassageCondition, LargestCableLeanMatchesBruteForce) {
  const double g = 9.81;
  struct Case { double a_max, tau; };
  // Tangent circle (4, 6, 9) and cut circle (10, 15, A = g, and 4 with tau above h*).
  for (const Case c : {Case{4.0, 0.5}, Case{6.0, 2.0}, Case{9.0, 0.5}, Case{10.0, 0.5}, Case{15.0, 0.5},
                       Case{9.81, 0.5}, Case{4.0, 9.0}}) {
    const double lean = largest_cable_lean(c.a_max, c.tau, g);
    const double sampled = brute_force_lean(c.a_max, c.tau, g, 200000);
    EXPECT_NEAR(lean, sampled, 1e-3) << "a_max " << c.a_max << " tau " << c.tau;
    std::printf("a_max %5.2f tau %4.2f: lean %.6f rad, sampled %.6f rad\n", c.a_max, c.tau, lean, sampled);
    EXPECT_LE(sampled, lean + 1e-9) << "a_max " << c.a_max << " tau " << c.tau;  // it is the supremum
  }
  EXPECT_NEAR(largest_cable_lean(4.08, 0.49, g), std::asin(4.08 / 9.81), 1e-15);
  EXPECT_NEAR(largest_cable_lean(4.08, 0.49, g) * 180 / kPi, 24.58, 0.01);
  EXPECT_DOUBLE_EQ(largest_cable_lean(0.0, 0.5, g), 0.0);
  EXPECT_THROW(largest_cable_lean(4.0, 0.0, g), std::invalid_argument);
  EXPECT_THROW(largest_cable_lean(4.0, 20.0, g), std::invalid_argument);  // no taut acceleration
}

// ---- 2. Walls and windows --------------------------------------------------------------

// A piece of a wall: [v0, v1] along the wall, [z0, z1] up, the wall's full thickness.
struct Piece { double v0, v1, z0, z1; };

// A floor-to-ceiling (z 0..4) wall with one window v in [w0, w1], z in [h0, h1]; pieces
// reach +-extent along the wall.
std::vector<Piece> one_window(double w0, double w1, double h0, double h1, double extent, double ceiling = 4.0) {
  return {{-extent, extent, 0.0, h0}, {-extent, extent, h1, ceiling}, {-extent, w0, h0, h1}, {w1, extent, h0, h1}};
}

// The pieces as axis-aligned boxes of a wall x in [x0, x1].
void add_axis_aligned(scenario::Scenario& s, double x0, double x1, const std::vector<Piece>& pieces) {
  for (const Piece& p : pieces) s.obstacles.push_back(scenario::AxisAlignedBox{{x0, p.v0, p.z0}, {x1, p.v1, p.z1}});
}

// The same wall turned by yaw_deg about the vertical through (x_centre, 0): each piece's
// centre rotated, the piece a box of that yaw.
void add_turned(scenario::Scenario& s, double x_centre, double thickness, double yaw_deg,
                const std::vector<Piece>& pieces) {
  const double c = std::cos(yaw_deg * kPi / 180), sn = std::sin(yaw_deg * kPi / 180);
  for (const Piece& p : pieces) {
    const double v = 0.5 * (p.v0 + p.v1);
    s.obstacles.push_back(scenario::TurnedBox{{x_centre - sn * v, c * v, 0.5 * (p.z0 + p.z1)},
                                              {thickness, p.v1 - p.v0, p.z1 - p.z0}, yaw_deg});
  }
}

scenario::Scenario corridor() {
  scenario::Scenario s;
  s.name = "passage";
  s.bounds = {{-1.0, -4.0, 0.0}, {21.0, 4.0, 4.0}};
  s.start.payload = {0.0, 0.0, 1.3};
  s.goal.payload = {20.0, 0.0, 1.3};
  return s;
}

void expect_the_window(const std::vector<Wall>& walls, double normal_deg) {
  ASSERT_EQ(walls.size(), 1u);
  const Wall& wall = walls.front();
  EXPECT_NEAR(wall.normal_deg, normal_deg, 1e-9);
  EXPECT_NEAR(wall.thickness, 0.4, 1e-9);
  EXPECT_EQ(wall.obstacles.size(), 4u);
  ASSERT_EQ(wall.windows.size(), 1u);
  EXPECT_NEAR(wall.windows[0].width, 0.9, 1e-9);
  EXPECT_NEAR(wall.windows[0].height, 0.72, 1e-9);
  EXPECT_NEAR(wall.windows[0].z_min, 1.0, 1e-9);
}

TEST(PassageWalls, AxisAlignedWallWithOneWindow) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2, one_window(-0.5, 0.4, 1.0, 1.72, 4.0));
  const std::vector<Wall> walls = find_walls(s);
  expect_the_window(walls, 0.0);
  EXPECT_NEAR((walls[0].crossing - Eigen::Vector3d(10.0, 0.0, 1.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((walls[0].windows[0].centre - Eigen::Vector3d(10.0, -0.05, 1.36)).norm(), 0.0, 1e-12);
}

TEST(PassageWalls, TurnedWallGivesTheSameWindow) {
  scenario::Scenario s = corridor();
  // Pieces to +-6 m: the turned wall must still span the bounds (8 m / cos 25 deg).
  add_turned(s, 10.0, 0.4, 25.0, one_window(-0.5, 0.4, 1.0, 1.72, 6.0));
  const std::vector<Wall> walls = find_walls(s);
  expect_the_window(walls, 25.0);
  // Its centre: 0.05 m to the right of (10, 0) along the wall, on the mid-plane.
  const double c = std::cos(25 * kPi / 180), sn = std::sin(25 * kPi / 180);
  EXPECT_NEAR((walls[0].windows[0].centre - Eigen::Vector3d(10.0 + 0.05 * sn, -0.05 * c, 1.36)).norm(), 0.0, 1e-9);
}

TEST(PassageWalls, AWallNotBetweenStartAndGoalIsNoWall) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2, one_window(-0.5, 0.4, 1.0, 1.72, 4.0));
  s.goal.payload = {8.0, 0.0, 1.3};
  EXPECT_TRUE(find_walls(s).empty());
  // Beyond the far face by less than the goal's tolerance: the check might end before it.
  s.goal.payload = {10.23, 0.0, 1.3};
  EXPECT_EQ(find_walls(s).size(), 1u);
  EXPECT_TRUE(find_walls(s, 0.0, 0.05).empty());
}

TEST(PassageWalls, TwoWindowsAreTwoWindows) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2,
                   {{-4.0, 4.0, 0.0, 1.0}, {-4.0, 4.0, 1.72, 4.0}, {-4.0, -2.0, 1.0, 1.72}, {-1.1, 0.5, 1.0, 1.72},
                    {1.4, 4.0, 1.0, 1.72}});
  const std::vector<Wall> walls = find_walls(s);
  ASSERT_EQ(walls.size(), 1u);
  ASSERT_EQ(walls[0].windows.size(), 2u);
  for (const WallWindow& w : walls[0].windows) {
    EXPECT_NEAR(w.width, 0.9, 1e-9);
    EXPECT_NEAR(w.height, 0.72, 1e-9);
  }
  EXPECT_NEAR(walls[0].windows[0].centre.y() + walls[0].windows[1].centre.y(), -1.55 + 0.95, 1e-9);
}

TEST(PassageWalls, AnOpeningUpToTheCeilingIsBoundedByTheBounds) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2, {{-4.0, 4.0, 0.0, 1.0}, {-4.0, -0.5, 1.0, 4.0}, {0.4, 4.0, 1.0, 4.0}});
  const std::vector<Wall> walls = find_walls(s);
  ASSERT_EQ(walls.size(), 1u);
  ASSERT_EQ(walls[0].windows.size(), 1u);
  EXPECT_NEAR(walls[0].windows[0].height, 3.0, 1e-9);
  EXPECT_NEAR(walls[0].windows[0].width, 0.9, 1e-9);
  EXPECT_NEAR(walls[0].windows[0].z_max, 4.0, 1e-12);
}

// ---- 3. The condition on the configured vehicle ----------------------------------------

vehicle::Vehicle configured_vehicle() { return vehicle::load_vehicle_file(kSource + "/config/vehicle.yaml"); }

TEST(PassageCondition, TheConfiguredVehicleDoesNotPassA072MetreWindowAtAmax4) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2, one_window(-0.5, 0.4, 1.0, 1.72, 4.0));
  const vehicle::Vehicle v = configured_vehicle();
  ASSERT_DOUBLE_EQ(v.a_max, 4.0);
  const PassageVerdict verdict = check_passages(s, v);
  EXPECT_TRUE(verdict.impassable);
  EXPECT_NEAR(verdict.largest_lean_rad, std::asin(4.08 / 9.81), 1e-12);
  // l sin(theta) = 0.278 < 0.4: the whole cable is inside the slab, l cos(theta) + r_L + r_Q.
  EXPECT_NEAR(verdict.need_height, 0.668 * std::cos(std::asin(4.08 / 9.81)) + 0.30, 1e-12);
  EXPECT_NEAR(verdict.need_height, 0.9075, 1e-4);
  EXPECT_NEAR(verdict.need_width, 0.36, 1e-12);
  EXPECT_NE(verdict.reason.find("0.72 m high and 0.90 m wide"), std::string::npos) << verdict.reason;
  EXPECT_NE(verdict.reason.find("needs 0.91 m high and 0.36 m wide"), std::string::npos) << verdict.reason;
  EXPECT_NE(verdict.reason.find("24.6 deg from vertical: a_max 4.08 m/s^2, taut margin 0.49 m/s^2"),
            std::string::npos)
      << verdict.reason;
  EXPECT_NE(verdict.reason.find("the wall at x = 10.00 m, y = 0.00 m (0.40 m thick)"), std::string::npos)
      << verdict.reason;

  // A 1.0 m window passes (0.907 m needed).
  scenario::Scenario wide = corridor();
  add_axis_aligned(wide, 9.8, 10.2, one_window(-0.5, 0.4, 1.0, 2.0, 4.0));
  const PassageVerdict passes = check_passages(wide, v);
  EXPECT_FALSE(passes.impassable) << passes.reason;
  ASSERT_EQ(passes.walls.size(), 1u);
  EXPECT_NEAR(passes.walls[0].need_height, 0.9075, 1e-4);
  EXPECT_TRUE(passes.reason.empty());

  // At a_max 10 the cable may lean 83.3 deg: l sin > d, d cot + r_L = 0.17 m, so the
  // spheres' 0.36 m decide, and 0.72 m passes.
  s.limits.a_max = 10.0;
  const PassageVerdict lean = check_passages(s, v);
  EXPECT_FALSE(lean.impassable) << lean.reason;
  EXPECT_NEAR(lean.largest_lean_rad * 180 / kPi, 83.26, 0.01);
  EXPECT_NEAR(lean.walls[0].need_height, 0.36, 1e-12);
}

TEST(PassageCondition, AClosedWallHasNoOpening) {
  scenario::Scenario s = corridor();
  add_axis_aligned(s, 9.8, 10.2, {{-4.0, 4.0, 0.0, 2.0}, {-5.0, 5.0, 2.0, 4.5}});
  const PassageVerdict verdict = check_passages(s, configured_vehicle());
  EXPECT_TRUE(verdict.impassable);
  EXPECT_EQ(verdict.reason, "the wall at x = 10.00 m, y = 0.00 m (0.40 m thick) closes the volume: no opening");
}

TEST(PassageCondition, IsCheapForTensOfBoxes) {
  scenario::Scenario s = corridor();
  for (int k = 0; k < 8; ++k) add_axis_aligned(s, 2.0 * k + 1.8, 2.0 * k + 2.2, one_window(-0.5, 0.4, 1.0, 2.0, 4.0));
  const vehicle::Vehicle v = configured_vehicle();
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kRuns = 100;
  for (int k = 0; k < kRuns; ++k) ASSERT_EQ(check_passages(s, v).walls.size(), 8u);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / kRuns;
  EXPECT_LT(us, 1000.0);  // 32 boxes; about 20-50 us on the development machine
  std::printf("check_passages, 32 boxes: %.1f us\n", us);
}

// The brief's third scene (0.6 m window in the 0.25 m wall at a_max 6) is not one the
// condition rejects: leaning 38.6 deg, the cable crosses 0.25 m of wall in 0.31 m of
// height, and with the payload leading 0.43 m is enough.
TEST(PassageCondition, A06MetreWindowInA025MetreWallIsNotRejectedAtAmax6) {
  scenario::Scenario s = corridor();
  s.limits.a_max = 6.0;
  add_axis_aligned(s, 9.875, 10.125, one_window(-0.45, 0.45, 1.1, 1.7, 4.0));
  const PassageVerdict verdict = check_passages(s, configured_vehicle());
  EXPECT_FALSE(verdict.impassable) << verdict.reason;
  ASSERT_EQ(verdict.walls.size(), 1u);
  const double lean = std::asin(6.12 / 9.81);
  EXPECT_NEAR(verdict.walls[0].need_height, 0.25 / std::tan(lean) + 0.12, 1e-12);
  EXPECT_NEAR(verdict.walls[0].need_height, 0.433, 1e-3);
}

}  // namespace
}  // namespace autotrans::planner
