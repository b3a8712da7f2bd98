#include "autotrans/planner/kinodynamic_astar.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include "analytic_fields.hpp"

namespace autotrans::planner {
namespace {

using test::AnalyticField;

struct PathCheck {
  double min_surface_clearance = 1e9;  // over payload, quadrotor and cable points, m
  double max_tilt = 0.0;               // of the cable from vertical, rad
};

// Independent dense re-check of a returned path: the body moves <= 1 mm between samples,
// the cable segment is probed every 5 mm, and limits are evaluated at every sample.
PathCheck recheck(const KinodynamicPath& path, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& goal, const AnalyticField& field,
                  const KinodynamicAstarParams& p) {
  PathCheck check;
  EXPECT_FALSE(path.empty());
  if (path.empty()) return check;
  EXPECT_LT((path.segments.front().start_position - start).norm(), 1e-12);
  const CubicSegment& last = path.segments.back();
  EXPECT_LT((last.position(last.duration) - goal).norm(), 1e-9);
  EXPECT_LT(last.velocity(last.duration).norm(), 1e-9);
  double effort = 0.0;
  for (std::size_t i = 0; i < path.segments.size(); ++i) {
    const CubicSegment& s = path.segments[i];
    if (i > 0) {
      const CubicSegment& prev = path.segments[i - 1];
      EXPECT_LT((prev.position(prev.duration) - s.start_position).norm(), 1e-9);
      EXPECT_LT((prev.velocity(prev.duration) - s.start_velocity).norm(), 1e-9);
    }
    // |a + g e_z| >= a_z + g >= epsilon bounds the cable's angular rate by |jerk| / epsilon.
    const double body_speed = p.v_max + p.cable_length * s.jerk().norm() / p.tension_epsilon;
    const int n = static_cast<int>(std::ceil(s.duration * body_speed / 1e-3)) + 1;
    double integral = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double t = s.duration * k / n;
      const Eigen::Vector3d x_l = s.position(t), v = s.velocity(t), a = s.acceleration(t);
      EXPECT_LE(v.norm(), p.v_max * (1 + 1e-9));
      EXPECT_LE(a.norm(), p.a_max * (1 + 1e-9));
      EXPECT_GE(a.z(), -p.gravity + p.tension_epsilon - 1e-9);
      const Eigen::Vector3d w = a + Eigen::Vector3d(0, 0, p.gravity);
      const Eigen::Vector3d rho = -w / w.norm();
      check.max_tilt = std::max(check.max_tilt, std::acos(std::clamp(-rho.z(), -1.0, 1.0)));
      const Eigen::Vector3d x_q = x_l - p.cable_length * rho;
      double clearance = std::min(field.distance(x_l) - p.payload_radius,
                                  field.distance(x_q) - p.quadrotor_radius);
      for (double along = 0.0; along <= p.cable_length; along += 5e-3) {
        clearance = std::min(clearance, field.distance(x_l - along * rho));
      }
      check.min_surface_clearance = std::min(check.min_surface_clearance, clearance);
      integral += a.squaredNorm() * (k == 0 || k == n ? 0.5 : 1.0) * s.duration / n;
    }
    effort += integral;
  }
  // Trapezoid error of a quadratic integrand is O(h^2); the effort is exact in the class.
  const double expected_cost = effort + p.lambda_T * path.duration();
  EXPECT_NEAR(path.cost, expected_cost, 1e-5 * expected_cost);
  EXPECT_GE(check.min_surface_clearance, p.safety_margin - p.check_spacing / 2 - 1e-9);
  return check;
}

KinodynamicAstarParams base_params() {
  KinodynamicAstarParams p;
  p.bounds_min = {-1.0, -3.0, 0.3};
  p.bounds_max = {11.0, 3.0, 3.0};
  return p;
}

AnalyticField with_floor(AnalyticField field) {
  field.add_box({-20, -20, -1}, {20, 20, 0});
  return field;
}

TEST(KinodynamicAstar, FreeSpaceReturnsTheAnalyticShotWithTheClosedFormCost) {
  KinodynamicAstarParams p = base_params();
  p.lambda_T = 2.0;
  KinodynamicAstar planner(p);
  const AnalyticField field = with_floor({});
  const Eigen::Vector3d start(0, 0, 1), goal(4, 2, 1.5);
  const KinodynamicAstarResult result = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.expansions, 1);
  ASSERT_EQ(result.path.segments.size(), 1u);
  // From rest: T* = sqrt(6 |dp| / sqrt(lambda)), J* = (4/3) lambda T*.
  const double T = std::sqrt(6.0 * (goal - start).norm() / std::sqrt(p.lambda_T));
  EXPECT_NEAR(result.path.duration(), T, 1e-9);
  EXPECT_NEAR(result.path.cost, 4.0 / 3.0 * p.lambda_T * T, 1e-9);
  recheck(result.path, start, goal, field, p);
}

TEST(KinodynamicAstar, WindowInAWallIsPassedWithAllBubblesClear) {
  const KinodynamicAstarParams p = base_params();
  AnalyticField field = with_floor({});
  // Wall x in [4.8, 5.2] across the whole box except a 1.6 m x 1.6 m window at y in [0.5, 2.1].
  field.add_box({4.8, -5, 0}, {5.2, 0.5, 5}).add_box({4.8, 2.1, 0}, {5.2, 5, 5});
  field.add_box({4.8, 0.5, 0}, {5.2, 2.1, 0.6}).add_box({4.8, 0.5, 2.2}, {5.2, 2.1, 5});
  KinodynamicAstar planner(p);
  const Eigen::Vector3d start(0, -1, 1), goal(10, -1, 1);
  const KinodynamicAstarResult result = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  ASSERT_TRUE(result.ok()) << result.message;
  recheck(result.path, start, goal, field, p);
  // The unweighted heuristic (unconstrained optimum) bounds every returned cost.
  EXPECT_LE(optimal_obvp_to_rest(goal - start, Eigen::Vector3d::Zero(), p.lambda_T).cost,
            result.path.cost);
}

TEST(KinodynamicAstar, MovingStartKeepsItsVelocityAndStaysClear) {
  const KinodynamicAstarParams p = base_params();
  AnalyticField field = with_floor({});
  field.add_box({4.8, -5, 0}, {5.2, 0.5, 5}).add_box({4.8, 2.1, 0}, {5.2, 5, 5});
  KinodynamicAstar planner(p);
  const Eigen::Vector3d start(0, -1, 1), start_velocity(2.0, -1.0, 0.5), goal(10, 1, 1.5);
  const KinodynamicAstarResult result = planner.search(start, start_velocity, goal, field);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.path.segments.front().start_velocity, start_velocity);
  EXPECT_LT((result.path.velocity(0.0) - start_velocity).norm(), 1e-15);
  recheck(result.path, start, goal, field, p);
}

TEST(KinodynamicAstar, RandomPillarForestsGivePathsThatStayClear) {
  const KinodynamicAstarParams p = base_params();
  KinodynamicAstar planner(p);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> x(2.0, 8.0), y(-2.5, 2.5);
  int successes = 0;
  for (int scene = 0; scene < 5; ++scene) {
    AnalyticField field = with_floor({});
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d c(x(rng), y(rng), 0.0);
      field.add_box(c + Eigen::Vector3d(-0.25, -0.25, 0), c + Eigen::Vector3d(0.25, 0.25, 4));
    }
    const Eigen::Vector3d start(0, 0, 1), goal(10, 0, 1);
    const KinodynamicAstarResult result = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
    if (!result.ok()) continue;
    ++successes;
    recheck(result.path, start, goal, field, p);
  }
  EXPECT_GE(successes, 4);
}

// A thin plate (x in [4.95, 5.05], w = 0.1 m) spanning the whole search box, with a
// horizontal slot of height h = 0.75 m at z in [1.0, 1.75]. Hanging, the system is
// r_L + l + r_Q = 0.968 m tall (1.068 m with the margins), so it cannot pass upright. With the
// cable tilted by theta and held fixed (one primitive), moving horizontally needs
// r_L + r_Q + 2m + l cos(theta) <= h (theta >= 58 deg); sliding along the cable's own axis needs
// 2 (r_Q + m) / sin(theta) + w cot(theta) <= h (theta >= 45 deg). |a| <= a_max caps the tilt at
// asin(a_max / g): 24 deg for 4 m/s^2, so only the raised a_max = 10 m/s^2 can pass.
AnalyticField slotted_plate() {
  AnalyticField field = with_floor({});
  field.add_box({4.95, -5, 0}, {5.05, 5, 1.0}).add_box({4.95, -5, 1.75}, {5.05, 5, 6});
  return field;
}

KinodynamicAstarParams slot_params(double a_max) {
  KinodynamicAstarParams p;
  p.bounds_min = {0.0, -1.0, 0.3};
  p.bounds_max = {10.0, 1.0, 3.0};
  p.a_max = a_max;
  p.input_samples_per_axis = 9;
  p.primitive_duration = 0.2;
  p.safety_margin = 0.05;
  p.check_spacing = 0.05;
  p.max_expansions = 40000;
  return p;
}

TEST(KinodynamicAstar, HorizontalSlotNeedsATiltedCableAndTheRaisedAccelerationLimit) {
  const AnalyticField field = slotted_plate();
  const Eigen::Vector3d start(2, 0, 1.2), goal(8, 0, 1.2);
  const KinodynamicAstarParams p = slot_params(10.0);
  KinodynamicAstar planner(p);
  const KinodynamicAstarResult result = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  ASSERT_TRUE(result.ok()) << result.message;
  const PathCheck check = recheck(result.path, start, goal, field, p);
  std::printf("slot: %d expansions, max tilt %.1f deg, min clearance %.4f m\n", result.expansions,
              check.max_tilt * 180 / M_PI, check.min_surface_clearance);
  // The path leans the cable further than any acceleration within 4 m/s^2 could.
  EXPECT_GT(check.max_tilt, std::asin(4.0 / p.gravity) + 0.1);

  KinodynamicAstarParams gentle = slot_params(4.0);
  gentle.max_expansions = 20000;
  KinodynamicAstar gentle_planner(gentle);
  const KinodynamicAstarResult refused =
      gentle_planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  EXPECT_EQ(refused.status, SearchStatus::kNoPathFound);
}

TEST(KinodynamicAstar, StartAndGoalChecksNameTheReason) {
  const KinodynamicAstarParams p = base_params();
  KinodynamicAstar planner(p);
  const Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  // A ceiling at z = 1.8: the payload at z = 1 has 0.8 m of room, but the hanging quadrotor
  // top is at 1 + 0.668 + 0.18 = 1.848 m, so only the whole-body check rejects the start.
  AnalyticField low_ceiling = with_floor({});
  low_ceiling.add_box({-1.0, -1.0, 1.8}, {1.0, 1.0, 3.0});
  KinodynamicAstarResult result = planner.search({0, 0, 1}, rest, {8, 0, 1}, low_ceiling);
  EXPECT_EQ(result.status, SearchStatus::kStartInCollision);
  EXPECT_EQ(result.message, "start in collision");
  result = planner.search({8, 0, 1}, rest, {0, 0, 1}, low_ceiling);
  EXPECT_EQ(result.status, SearchStatus::kGoalInCollision);
  EXPECT_EQ(result.message, "goal in collision");
  AnalyticField ball = with_floor({});
  ball.add_ball({8, 0, 1}, 0.3);
  result = planner.search({0, 0, 1}, rest, {8.2, 0, 1.05}, ball);
  EXPECT_EQ(result.status, SearchStatus::kGoalInCollision);
  result = planner.search({0, 0, 1}, rest, {12, 0, 1}, ball);
  EXPECT_EQ(result.status, SearchStatus::kGoalOutsideBounds);
  EXPECT_EQ(result.message, "goal outside bounds");
  result = planner.search({0, 0, 1}, Eigen::Vector3d(3.5, 0, 0), {8, 0, 1}, ball);
  EXPECT_EQ(result.status, SearchStatus::kStartInfeasible);
  EXPECT_TRUE(result.path.empty());
}

TEST(KinodynamicAstar, EnclosedGoalExhaustsTheExpansionBudget) {
  KinodynamicAstarParams p = base_params();
  p.max_expansions = 3000;
  KinodynamicAstar planner(p);
  AnalyticField field = with_floor({});
  // Closed shell (0.2 m walls) around the goal at (8, 0, 1.2), inner room 1.6 x 1.6 x 1.6 m.
  const Eigen::Vector3d lo(7.2, -0.8, 0.4), hi(8.8, 0.8, 2.2);
  const Eigen::Vector3d w(0.2, 0.2, 0.2);
  field.add_box({lo.x() - w.x(), lo.y() - w.y(), lo.z() - w.z()}, {hi.x() + w.x(), hi.y() + w.y(), lo.z()});
  field.add_box({lo.x() - w.x(), lo.y() - w.y(), hi.z()}, {hi.x() + w.x(), hi.y() + w.y(), hi.z() + w.z()});
  field.add_box({lo.x() - w.x(), lo.y() - w.y(), lo.z()}, {lo.x(), hi.y() + w.y(), hi.z()});
  field.add_box({hi.x(), lo.y() - w.y(), lo.z()}, {hi.x() + w.x(), hi.y() + w.y(), hi.z()});
  field.add_box({lo.x(), lo.y() - w.y(), lo.z()}, {hi.x(), lo.y(), hi.z()});
  field.add_box({lo.x(), hi.y(), lo.z()}, {hi.x(), hi.y() + w.y(), hi.z()});
  const KinodynamicAstarResult result =
      planner.search({0, 0, 1}, Eigen::Vector3d::Zero(), {8, 0, 1.2}, field);
  EXPECT_EQ(result.status, SearchStatus::kNoPathFound);
  EXPECT_EQ(result.expansions, 3000);
  EXPECT_EQ(result.message, "no path found within 3000 expansions");
}

TEST(KinodynamicAstar, SameInputGivesBitIdenticalOutputAcrossReuseAndInstances) {
  const KinodynamicAstarParams p = base_params();
  AnalyticField field = with_floor({});
  field.add_box({3, -1.5, 0}, {3.6, 0.4, 4}).add_box({6, -0.2, 0}, {6.5, 2.5, 4});
  const Eigen::Vector3d start(0, 0, 1), goal(10, 0.5, 1.4);
  KinodynamicAstar planner(p);
  const KinodynamicAstarResult first = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  ASSERT_TRUE(first.ok()) << first.message;
  // Another search in between dirties the reused pools.
  (void)planner.search({1, 1, 2}, Eigen::Vector3d::Zero(), {9, -2, 1}, field);
  const KinodynamicAstarResult again = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
  KinodynamicAstar fresh(p);
  const KinodynamicAstarResult other = fresh.search(start, Eigen::Vector3d::Zero(), goal, field);
  for (const KinodynamicAstarResult* r : {&again, &other}) {
    ASSERT_EQ(r->path.segments.size(), first.path.segments.size());
    EXPECT_EQ(r->expansions, first.expansions);
    EXPECT_EQ(r->path.cost, first.path.cost);
    for (std::size_t i = 0; i < first.path.segments.size(); ++i) {
      EXPECT_EQ(r->path.segments[i].start_position, first.path.segments[i].start_position);
      EXPECT_EQ(r->path.segments[i].c2, first.path.segments[i].c2);
      EXPECT_EQ(r->path.segments[i].c3, first.path.segments[i].c3);
      EXPECT_EQ(r->path.segments[i].duration, first.path.segments[i].duration);
    }
  }
  recheck(first.path, start, goal, field, p);
}

TEST(KinodynamicAstarParams, ValidateNamesTheOffendingField) {
  const std::vector<std::pair<std::string, std::function<void(KinodynamicAstarParams&)>>> cases = {
      {"position_resolution", [](auto& q) { q.position_resolution = 0.0; }},
      {"velocity_resolution", [](auto& q) { q.velocity_resolution = -1.0; }},
      {"primitive_duration", [](auto& q) { q.primitive_duration = 0.0; }},
      {"input_samples_per_axis", [](auto& q) { q.input_samples_per_axis = 1; }},
      {"lambda_T", [](auto& q) { q.lambda_T = 0.0; }},
      {"heuristic_weight", [](auto& q) { q.heuristic_weight = 0.5; }},
      {"max_expansions", [](auto& q) { q.max_expansions = 0; }},
      {"shot_interval", [](auto& q) { q.shot_interval = 0; }},
      {"shot_retries", [](auto& q) { q.shot_retries = -1; }},
      {"shot_slowdown", [](auto& q) { q.shot_slowdown = 1.0; }},
      {"v_max", [](auto& q) { q.v_max = 0.0; }},
      {"a_max", [](auto& q) { q.a_max = -4.0; }},
      {"tension_epsilon", [](auto& q) { q.tension_epsilon = 10.0; }},
      {"cable_length", [](auto& q) { q.cable_length = 0.0; }},
      {"payload_radius", [](auto& q) { q.payload_radius = 0.0; }},
      {"quadrotor_radius", [](auto& q) { q.quadrotor_radius = -0.1; }},
      {"cable_bubble_radius", [](auto& q) { q.cable_bubble_radius = 0.0; }},
      {"safety_margin", [](auto& q) { q.safety_margin = 0.0; }},
      {"check_spacing", [](auto& q) { q.check_spacing = 0.25; }},
      {"bounds_max", [](auto& q) { q.bounds_max.x() = q.bounds_min.x(); }},
  };
  EXPECT_NO_THROW(KinodynamicAstarParams{}.validate());
  for (const auto& [field, spoil] : cases) {
    KinodynamicAstarParams q;
    spoil(q);
    try {
      q.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
    EXPECT_THROW(KinodynamicAstar{q}, std::invalid_argument) << field;
  }
}

TEST(KinodynamicAstar, InputSetRespectsTheNormAndTensionLimits) {
  KinodynamicAstarParams p;
  p.a_max = 10.0;
  p.input_samples_per_axis = 5;  // values -10, -5, 0, 5, 10 per axis
  const KinodynamicAstar planner(p);
  int expected = 0;  // grid points with |u| <= 10 and u.z >= -9.31
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k)
        if (25.0 * (i * i + j * j + k * k) <= 100.0 && 5.0 * k >= -9.31) ++expected;
  EXPECT_EQ(static_cast<int>(planner.inputs().size()), expected);
  for (const Eigen::Vector3d& u : planner.inputs()) {
    EXPECT_LE(u.norm(), 10.0 + 1e-12);
    EXPECT_GE(u.z(), -p.gravity + p.tension_epsilon);
  }
}

TEST(KinodynamicAstar, SwingInputsLeanTheCableAsAskedWithinTheLimits) {
  KinodynamicAstarParams p;
  p.a_max = 9.5;
  p.input_samples_per_axis = 3;
  p.lean_input_azimuths = 8;
  p.lean_input_steps = 2;
  p.lean_input_max_deg = 60.0;
  const KinodynamicAstar planner(p);
  const KinodynamicAstar grid_only([&] {
    KinodynamicAstarParams q = p;
    q.lean_input_azimuths = 0;
    return q;
  }());
  const std::size_t grid = grid_only.inputs().size();
  // Leans 30 and 60 degrees, 8 azimuths, two magnitudes each.
  ASSERT_EQ(planner.inputs().size(), grid + 2 * 8 * 2);
  for (std::size_t i = grid; i < planner.inputs().size(); ++i) {
    const Eigen::Vector3d u = planner.inputs()[i];
    const Eigen::Vector3d w = u + Eigen::Vector3d(0, 0, p.gravity);  // along the cable
    const double lean = std::acos(w.z() / w.norm()) * 180.0 / M_PI;
    const int step = static_cast<int>((i - grid) / 16) + 1;
    EXPECT_NEAR(lean, 30.0 * step, 1e-9);
    EXPECT_LE(u.norm(), p.a_max + 1e-9);
    EXPECT_GE(u.z(), -p.gravity + p.tension_epsilon - 1e-9);
    const double azimuth = std::atan2(w.y(), w.x());
    const double expected = 2.0 * M_PI * static_cast<double>(((i - grid) % 16) / 2) / 8.0;
    EXPECT_NEAR(std::remainder(azimuth - expected, 2.0 * M_PI), 0.0, 1e-9);
  }
  // The two magnitudes are the ends of the feasible range: the larger reaches |u| = a_max.
  EXPECT_NEAR(planner.inputs()[grid].norm(), p.a_max, 1e-6);
  // The grid's corners lean at most 45 degrees here (u = (9.5, 0, 0) / sqrt 2 ...); the
  // swing inputs reach 60.
  double grid_lean = 0.0;
  for (const Eigen::Vector3d& u : grid_only.inputs()) {
    const Eigen::Vector3d w = u + Eigen::Vector3d(0, 0, p.gravity);
    grid_lean = std::max(grid_lean, std::acos(w.z() / w.norm()));
  }
  EXPECT_LT(grid_lean * 180.0 / M_PI, 50.0);
}

TEST(KinodynamicAstar, DeadlineEndsTheSearchWithNoPath) {
  KinodynamicAstarParams p = base_params();
  p.max_expansions = 1000000;
  KinodynamicAstar planner(p);
  planner.set_deadline(std::chrono::steady_clock::now());  // already passed
  AnalyticField field = with_floor({});
  field.add_box({4, -10, 0}, {4.2, 10, 10});  // a wall across the whole volume: no way through
  const KinodynamicAstarResult result = planner.search({0, 0, 1}, Eigen::Vector3d::Zero(), {8, 0, 1}, field);
  EXPECT_EQ(result.status, SearchStatus::kNoPathFound);
  EXPECT_EQ(result.expansions, 0);  // the clock is read before the first expansion (then every 16)
  EXPECT_EQ(result.message, "no path found within the time budget (0 expansions)");
}

}  // namespace
}  // namespace autotrans::planner
