#include "autotrans/planner/whole_body_bubbles.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic_fields.hpp"

namespace autotrans::planner {
namespace {

constexpr double kGravity = 9.81;

TEST(CableDirection, IsTheUnitVectorOfEquationFive) {
  EXPECT_LT((cable_direction(Eigen::Vector3d::Zero(), kGravity) - Eigen::Vector3d(0, 0, -1)).norm(),
            1e-15);
  // Accelerating at g along +x: a + g e_z = (g, 0, g), rho = -(1, 0, 1)/sqrt(2) (tilted 45 deg).
  const Eigen::Vector3d rho = cable_direction(Eigen::Vector3d(kGravity, 0, 0), kGravity);
  EXPECT_LT((rho - Eigen::Vector3d(-1, 0, -1) / std::sqrt(2.0)).norm(), 1e-15);
  EXPECT_NEAR(cable_direction(Eigen::Vector3d(1.0, -2.0, -9.0), kGravity).norm(), 1.0, 1e-15);
}

TEST(WholeBodyBubbles, CableSpheresCoverTheSegmentWithinTheAllowedRadius) {
  const double l = 0.668, r_c = 0.05;
  const WholeBodyBubbles bubbles(l, 0.12, 0.18, r_c);
  ASSERT_GE(bubbles.bubbles().size(), 3u);
  EXPECT_DOUBLE_EQ(bubbles.bubbles()[0].radius, 0.12);
  EXPECT_DOUBLE_EQ(bubbles.bubbles()[1].distance_from_payload, l);
  for (std::size_t i = 2; i < bubbles.bubbles().size(); ++i) {
    EXPECT_LE(bubbles.bubbles()[i].radius, r_c);
  }
  for (double s = 0.0; s <= l; s += 1e-3) {  // every millimetre of the cable is inside a bubble
    double worst_gap = 1e9;
    for (const auto& bubble : bubbles.bubbles()) {
      worst_gap = std::min(worst_gap, std::abs(s - bubble.distance_from_payload) - bubble.radius);
    }
    EXPECT_LE(worst_gap, 1e-12) << "cable point " << s;
  }
}

TEST(WholeBodyBubbles, ClearFlipsAtTheQuadrotorMarginUnderACeiling) {
  const double l = 0.668, r_q = 0.18, margin = 0.1;
  const WholeBodyBubbles bubbles(l, 0.12, r_q, 0.05);
  test::AnalyticField ceiling;
  ceiling.add_box({-5, -5, 3.0}, {5, 5, 4.0});
  const DistanceFieldRef<test::AnalyticField> field(ceiling);
  const Eigen::Vector3d hanging(0, 0, -1);
  const double threshold = 3.0 - l - r_q - margin;  // highest payload z that stays clear
  EXPECT_TRUE(bubbles.clear(field, {0, 0, threshold - 1e-9}, hanging, margin));
  EXPECT_FALSE(bubbles.clear(field, {0, 0, threshold + 1e-9}, hanging, margin));
  EXPECT_NEAR(bubbles.min_surface_clearance(field, {0, 0, threshold}, hanging), margin, 1e-12);
}

}  // namespace
}  // namespace autotrans::planner
