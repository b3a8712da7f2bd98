// KinodynamicAstar::joint_is_clear: the cable swung about the payload between the
// directions of two inputs, against a brute-force sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analytic_fields.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"

namespace autotrans::planner {
namespace {

using test::AnalyticField;

// min over the great-circle arc (1e-4 rad steps) and over the bubbles of clearance minus
// (radius + margin), m.
double brute_force_excess(const KinodynamicAstar& search, const Eigen::Vector3d& payload,
                          const Eigen::Vector3d& before, const Eigen::Vector3d& after,
                          const AnalyticField& field) {
  const KinodynamicAstarParams& p = search.params();
  const Eigen::Vector3d a = cable_direction(before, p.gravity), b = cable_direction(after, p.gravity);
  const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  const int steps = std::max(1, static_cast<int>(std::ceil(angle / 1e-4)));
  double worst = 1e9;
  for (int k = 0; k <= steps; ++k) {
    const double s = angle * k / steps;
    const Eigen::Vector3d rho =
        angle > 0.0 ? Eigen::Vector3d((std::sin(angle - s) * a + std::sin(s) * b) / std::sin(angle)) : a;
    for (const WholeBodyBubbles::Bubble& bubble : search.bubbles().bubbles()) {
      if (bubble.distance_from_payload <= 0.0) continue;
      worst = std::min(worst, field.distance(WholeBodyBubbles::centre(bubble, payload, rho)) -
                                  bubble.radius - p.safety_margin);
    }
  }
  return worst;
}

TEST(JointSwing, SwingThroughAnObstacleBetweenTwoClearEndsIsRejected) {
  KinodynamicAstarParams p;
  p.a_max = 10.0;
  const KinodynamicAstar search(p);
  const Eigen::Vector3d payload(0, 0, 1);
  // A small ball where the hanging quadrotor would be: both end tilts (about 42.5 degrees
  // forward and back) keep every bubble clear, the swing between them passes through it.
  AnalyticField analytic;
  analytic.add_ball(payload + Eigen::Vector3d(0, 0, p.cable_length), 0.05);
  const DistanceFieldRef<AnalyticField> field(analytic);
  const Eigen::Vector3d forward(9, 0, 0), back(-9, 0, 0);
  EXPECT_TRUE(search.bubbles().clear(field, payload, cable_direction(forward, p.gravity), p.safety_margin));
  EXPECT_TRUE(search.bubbles().clear(field, payload, cable_direction(back, p.gravity), p.safety_margin));
  EXPECT_FALSE(search.joint_is_clear(payload, forward, back, field));
  EXPECT_LT(brute_force_excess(search, payload, forward, back, analytic), -0.2);
  EXPECT_TRUE(search.joint_is_clear(payload, forward, forward, field));
  // Swinging only sideways (about x) stays clear of the ball.
  EXPECT_TRUE(search.joint_is_clear(payload, forward, Eigen::Vector3d(9, 4, 0), field));
}

TEST(JointSwing, AgreesWithABruteForceSweepOnRandomScenes) {
  KinodynamicAstarParams p;
  p.a_max = 10.0;
  const KinodynamicAstar search(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d payload(0, 0, 1);
  const auto random_input = [&] {
    Eigen::Vector3d u;
    do {
      u = 10.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    } while (u.norm() > 10.0 || u.z() < -p.gravity + p.tension_epsilon);
    return u;
  };
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    AnalyticField field;
    for (int k = 0; k < 3; ++k) {
      field.add_ball(payload + Eigen::Vector3d(0.9 * unit(rng), 0.9 * unit(rng), 0.4 + 0.5 * unit(rng)),
                     0.05 + 0.1 * (unit(rng) + 1.0));
    }
    const Eigen::Vector3d before = random_input(), after = random_input();
    const DistanceFieldRef<AnalyticField> ref(field);
    const auto end_clear = [&](const Eigen::Vector3d& u) {
      return search.bubbles().clear(ref, payload, cable_direction(u, p.gravity), p.safety_margin);
    };
    if (!end_clear(before) || !end_clear(after)) continue;  // the segments' checks reject those
    const double excess = brute_force_excess(search, payload, before, after, field);
    if (search.joint_is_clear(payload, before, after, ref)) {
      ++accepted;  // between its samples clearance drops by at most check_spacing / 2
      EXPECT_GE(excess, -p.check_spacing / 2 - 1e-9) << trial;
    } else {
      ++rejected;  // a sample on the arc broke the margin (brute-force grid within 1e-4 m)
      EXPECT_LT(excess, 1e-4) << trial;
    }
  }
  std::printf("joint sweep: %d accepted, %d rejected\n", accepted, rejected);
  EXPECT_GT(accepted, 50);
  EXPECT_GT(rejected, 50);
}

}  // namespace
}  // namespace autotrans::planner
