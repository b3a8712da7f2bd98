// Exact per-solid formulas (src/geometry.hpp): signed distance against hand-computed
// values, ray intervals against analytic values, segment minima against dense
// sampling.
#include "geometry.hpp"
#include "sampled_minimum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace autotrans::scenario::geometry {
namespace {

using Eigen::Vector3d;

// ---- Signed distance, hand-computed ----

TEST(BoxSignedDistance, HandComputedValues) {
  const Vector3d h(1.0, 2.0, 3.0);
  EXPECT_DOUBLE_EQ(box_signed_distance({3.0, 0.0, 0.0}, h), 2.0);             // +x face
  EXPECT_DOUBLE_EQ(box_signed_distance({0.0, -2.5, 1.0}, h), 0.5);            // -y face
  EXPECT_DOUBLE_EQ(box_signed_distance({0.5, 0.5, 7.0}, h), 4.0);             // +z face
  EXPECT_DOUBLE_EQ(box_signed_distance({2.0, 3.0, 0.0}, h), std::sqrt(2.0));  // edge
  EXPECT_DOUBLE_EQ(box_signed_distance({-4.0, 0.0, -7.0}, h), 5.0);           // edge (3-4-5)
  EXPECT_DOUBLE_EQ(box_signed_distance({2.0, 4.0, 6.0}, h), std::sqrt(14.0)); // corner
  EXPECT_DOUBLE_EQ(box_signed_distance({-2.0, -4.0, -6.0}, h), std::sqrt(14.0));
  EXPECT_DOUBLE_EQ(box_signed_distance({1.0, 0.0, 0.0}, h), 0.0);             // on the face
  EXPECT_DOUBLE_EQ(box_signed_distance({0.5, 0.0, 0.0}, h), -0.5);            // inside, nearest x
  EXPECT_DOUBLE_EQ(box_signed_distance({0.0, 1.75, 0.0}, h), -0.25);          // nearest y
  EXPECT_NEAR(box_signed_distance({0.0, 0.0, -2.9}, h), -0.1, 1e-15);          // nearest z
  EXPECT_DOUBLE_EQ(box_signed_distance({0.0, 0.0, 0.0}, h), -1.0);            // centre
  EXPECT_EQ(box_closest_point({3.0, -5.0, 0.5}, h), Vector3d(1.0, -2.0, 0.5));
  EXPECT_EQ(box_closest_point({0.5, 0.5, 0.5}, h), Vector3d(0.5, 0.5, 0.5));
}

TEST(BoxSignedDistance, CornerFormMatchesCentredForm) {
  const Vector3d lo(-1.0, 2.0, 0.5), hi(3.0, 2.5, 4.0);
  EXPECT_DOUBLE_EQ(corner_box_signed_distance({4.0, 2.25, 1.0}, lo, hi), 1.0);
  EXPECT_DOUBLE_EQ(corner_box_signed_distance({4.0, 3.5, 5.0}, lo, hi), std::sqrt(3.0));
  EXPECT_NEAR(corner_box_signed_distance({0.0, 2.2, 2.0}, lo, hi), -0.2, 1e-15);
}

TEST(CylinderSignedDistance, HandComputedValues) {
  const double r = 1.0, hh = 2.0;
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({3.0, 0.0, 0.0}, r, hh), 2.0);   // side
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({3.0, 4.0, 1.0}, r, hh), 4.0);   // side, |xy| = 5
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.3, 0.4, 5.0}, r, hh), 3.0);   // cap
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.0, 0.0, -2.5}, r, hh), 0.5);  // bottom cap
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({2.0, 0.0, 3.0}, r, hh), std::sqrt(2.0));  // rim
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.0, -4.0, -6.0}, r, hh), 5.0);  // rim, 3-4-5
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.3, 0.4, 0.0}, r, hh), -0.5);   // inside, side nearer
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.0, 0.0, 1.8}, r, hh), -0.2);   // inside, cap nearer
  EXPECT_DOUBLE_EQ(cylinder_signed_distance({0.0, 0.0, 0.0}, r, hh), -1.0);
  const Vector3d q = cylinder_closest_point({3.0, 4.0, 5.0}, r, hh);
  EXPECT_DOUBLE_EQ(q.x(), 0.6);
  EXPECT_DOUBLE_EQ(q.y(), 0.8);
  EXPECT_DOUBLE_EQ(q.z(), 2.0);
}

TEST(SphereSignedDistance, HandComputedValues) {
  EXPECT_DOUBLE_EQ(sphere_signed_distance({3.0, 4.0, 0.0}, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(sphere_signed_distance({0.0, -1.0, 0.0}, 2.0), -1.0);
  EXPECT_DOUBLE_EQ(sphere_signed_distance({0.0, 0.0, 0.0}, 2.0), -2.0);
  const Vector3d q = sphere_closest_point({0.0, 6.0, 8.0}, 2.0);
  EXPECT_DOUBLE_EQ(q.y(), 1.2);
  EXPECT_DOUBLE_EQ(q.z(), 1.6);
}

// ---- Ray intervals, analytic ----

TEST(RayInterval, BoxAxisDiagonalGrazingAndMiss) {
  const Vector3d h(1.0, 1.0, 1.0);
  double t_in = 0, t_out = 0;
  ASSERT_TRUE(box_ray_interval({-5.0, 0.5, 0.0}, {1.0, 0.0, 0.0}, h, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, 4.0);
  EXPECT_DOUBLE_EQ(t_out, 6.0);
  const Vector3d diagonal = Vector3d(1.0, 1.0, 1.0).normalized();
  ASSERT_TRUE(box_ray_interval({-3.0, -3.0, -3.0}, diagonal, h, t_in, t_out));
  EXPECT_NEAR(t_in, 2.0 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t_out, 4.0 * std::sqrt(3.0), 1e-12);
  // The box is closed: a ray along a face still meets it.
  ASSERT_TRUE(box_ray_interval({-5.0, 1.0, 0.0}, {1.0, 0.0, 0.0}, h, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, 4.0);
  EXPECT_FALSE(box_ray_interval({-5.0, 1.0 + 1e-12, 0.0}, {1.0, 0.0, 0.0}, h, t_in, t_out));
  EXPECT_FALSE(box_ray_interval({-5.0, 0.0, 0.0}, Vector3d(1.0, 0.5, 0.0).normalized(), h, t_in, t_out));
  // Origin inside: t_in < 0 < t_out; first_hit gives 0. Behind: no hit.
  ASSERT_TRUE(box_ray_interval({0.25, 0.0, 0.0}, {-1.0, 0.0, 0.0}, h, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, -0.75);
  EXPECT_DOUBLE_EQ(t_out, 1.25);
  double t = -1;
  ASSERT_TRUE(first_hit(t_in, t_out, t));
  EXPECT_EQ(t, 0.0);
  ASSERT_TRUE(box_ray_interval({5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, h, t_in, t_out));
  EXPECT_FALSE(first_hit(t_in, t_out, t));
  // Oblique ray of a 3-4-5 triangle into a flat box.
  ASSERT_TRUE(box_ray_interval({-4.0, -3.0, 0.0}, {0.8, 0.6, 0.0}, {1.0, 0.5, 1.0}, t_in, t_out));
  EXPECT_NEAR(t_in, 25.0 / 6.0, 1e-12);   // y = -0.5 at 25/6 is later than x = -1 at 3.75
  EXPECT_NEAR(t_out, 35.0 / 6.0, 1e-12);  // y = 0.5 at 35/6 is earlier than x = 1 at 6.25
}

TEST(RayInterval, CylinderSideCapAndMiss) {
  const double r = 1.0, hh = 1.0;
  double t_in = 0, t_out = 0;
  ASSERT_TRUE(cylinder_ray_interval({-5.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, r, hh, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, 4.0);
  EXPECT_DOUBLE_EQ(t_out, 6.0);
  ASSERT_TRUE(cylinder_ray_interval({-5.0, 0.6, 0.0}, {1.0, 0.0, 0.0}, r, hh, t_in, t_out));
  EXPECT_NEAR(t_in, 4.2, 1e-12);  // chord half length sqrt(1 - 0.36) = 0.8
  EXPECT_NEAR(t_out, 5.8, 1e-12);
  ASSERT_TRUE(cylinder_ray_interval({0.5, 0.0, 5.0}, {0.0, 0.0, -1.0}, r, hh, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, 4.0);  // top cap
  EXPECT_DOUBLE_EQ(t_out, 6.0);
  // Enters through the top cap, leaves through the side.
  ASSERT_TRUE(cylinder_ray_interval({0.0, 0.0, 3.0}, {0.28, 0.0, -0.96}, r, hh, t_in, t_out));
  EXPECT_NEAR(t_in, 2.0 / 0.96, 1e-12);
  EXPECT_NEAR(t_out, 1.0 / 0.28, 1e-12);
  // Would meet the infinite cylinder, but above the cap.
  EXPECT_FALSE(cylinder_ray_interval({0.0, 0.0, 3.0}, {0.6, 0.0, -0.8}, r, hh, t_in, t_out));
  EXPECT_FALSE(cylinder_ray_interval({-5.0, 1.5, 0.0}, {1.0, 0.0, 0.0}, r, hh, t_in, t_out));
  EXPECT_FALSE(cylinder_ray_interval({1.5, 0.0, 5.0}, {0.0, 0.0, -1.0}, r, hh, t_in, t_out));
  EXPECT_FALSE(cylinder_ray_interval({0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}, r, hh, t_in, t_out));
}

TEST(RayInterval, SphereChordTangentAndMiss) {
  double t_in = 0, t_out = 0;
  ASSERT_TRUE(sphere_ray_interval({-5.0, 0.6, 0.0}, {1.0, 0.0, 0.0}, 1.0, t_in, t_out));
  EXPECT_NEAR(t_in, 4.2, 1e-12);
  EXPECT_NEAR(t_out, 5.8, 1e-12);
  const Vector3d d = Vector3d(1.0, 2.0, 2.0) / 3.0;
  ASSERT_TRUE(sphere_ray_interval(-6.0 * d, d, 2.0, t_in, t_out));
  EXPECT_NEAR(t_in, 4.0, 1e-12);
  EXPECT_NEAR(t_out, 8.0, 1e-12);
  EXPECT_FALSE(sphere_ray_interval({-5.0, 1.0 + 1e-9, 0.0}, {1.0, 0.0, 0.0}, 1.0, t_in, t_out));
  ASSERT_TRUE(sphere_ray_interval({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 3.0, t_in, t_out));
  EXPECT_DOUBLE_EQ(t_in, -3.0);
  EXPECT_DOUBLE_EQ(t_out, 3.0);
}

// ---- Segment minima, against dense sampling ----

using test_support::sampled_minimum;

struct SegmentCase {
  Vector3d a, b;
};

// Uniform segments in a cube, segments through the centre (crossing the solid),
// segments with both ends inside, axis-parallel ones and points.
std::vector<SegmentCase> segments(std::mt19937& rng, const Vector3d& h) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto random_vector = [&]() { return Vector3d(u(rng), u(rng), u(rng)); };
  std::vector<SegmentCase> cases;
  const double far = 3.0 * h.maxCoeff();
  for (int i = 0; i < 150; ++i) cases.push_back({far * random_vector(), far * random_vector()});
  for (int i = 0; i < 150; ++i) {
    const Vector3d a = far * random_vector().normalized();
    cases.push_back({a, -a * (0.5 + 0.5 * (u(rng) + 1.0)) + 0.3 * h.minCoeff() * random_vector()});
  }
  for (int i = 0; i < 60; ++i) {
    cases.push_back({random_vector().cwiseProduct(h) * 0.95, random_vector().cwiseProduct(h) * 0.95});
  }
  for (int i = 0; i < 60; ++i) {
    Vector3d a = far * random_vector(), b = a;
    b[i % 3] += far * u(rng) * 2.0;
    cases.push_back({a, b});
  }
  for (int i = 0; i < 10; ++i) {
    const Vector3d a = far * random_vector();
    cases.push_back({a, a});
  }
  return cases;
}

template <class Sd, class Minimum>
void check_segments(const char* what, const std::vector<SegmentCase>& cases, const Sd& sd,
                    const Minimum& minimum) {
  int crossing = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [a, b] = cases[i];
    const auto g = [&](double t) { return sd(Vector3d(a + t * (b - a))); };
    const SegmentMinimum result = minimum(a, b);
    const double sampled = sampled_minimum(g);
    if (sampled < 0.0 && sd(a) > 0.0 && sd(b) > 0.0) ++crossing;
    ASSERT_NEAR(result.clearance, sampled, 1e-6) << what << " case " << i << " a " << a.transpose()
                                                 << " b " << b.transpose();
    // An exact minimum is never above a sample.
    EXPECT_LE(result.clearance, sampled + 1e-12) << what << " case " << i;
    ASSERT_GE(result.t, 0.0);
    ASSERT_LE(result.t, 1.0);
    EXPECT_NEAR(g(result.t), result.clearance, 1e-9) << what << " case " << i;
  }
  EXPECT_GE(crossing, 100) << what << ": too few segments crossing the solid";
}

TEST(SegmentMinimum, BoxMatchesDenseSampling) {
  std::mt19937 rng(20261214);
  const Vector3d h(0.5, 1.0, 1.5);
  check_segments("box", segments(rng, h),
                 [&](const Vector3d& p) { return box_signed_distance(p, h); },
                 [&](const Vector3d& a, const Vector3d& b) { return box_segment_minimum(a, b, h); });
}

TEST(SegmentMinimum, CubeOfALeafMatchesDenseSampling) {
  std::mt19937 rng(7);
  const Vector3d h = Vector3d::Constant(0.04);
  check_segments("cube", segments(rng, h),
                 [&](const Vector3d& p) { return box_signed_distance(p, h); },
                 [&](const Vector3d& a, const Vector3d& b) { return box_segment_minimum(a, b, h); });
}

TEST(SegmentMinimum, CylinderMatchesDenseSampling) {
  std::mt19937 rng(11);
  const double r = 0.7, hh = 1.2;
  auto cases = segments(rng, {r, r, hh});
  // Vertical segments and segments within the cap slab.
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const Vector3d a(2.0 * u(rng), 2.0 * u(rng), 3.0 * u(rng));
    cases.push_back({a, Vector3d(a.x(), a.y(), 3.0 * u(rng))});
    cases.push_back({Vector3d(2.0 * u(rng), 2.0 * u(rng), hh * u(rng)),
                     Vector3d(2.0 * u(rng), 2.0 * u(rng), hh * u(rng))});
  }
  check_segments("cylinder", cases,
                 [&](const Vector3d& p) { return cylinder_signed_distance(p, r, hh); },
                 [&](const Vector3d& a, const Vector3d& b) {
                   return cylinder_segment_minimum(a, b, r, hh);
                 });
}

TEST(SegmentMinimum, SphereMatchesDenseSampling) {
  std::mt19937 rng(3);
  const double r = 0.9;
  check_segments("sphere", segments(rng, Vector3d::Constant(r)),
                 [&](const Vector3d& p) { return sphere_signed_distance(p, r); },
                 [&](const Vector3d& a, const Vector3d& b) { return sphere_segment_minimum(a, b, r); });
}

TEST(SegmentMinimum, HandComputedCases) {
  const Vector3d h(1.0, 1.0, 1.0);
  // Passing 0.5 above the top face.
  auto m = box_segment_minimum({-3.0, 0.0, 1.5}, {3.0, 0.0, 1.5}, h);
  EXPECT_DOUBLE_EQ(m.clearance, 0.5);
  // Through the centre: deepest point is the centre, depth 1.
  m = box_segment_minimum({-3.0, 0.0, 0.0}, {3.0, 0.0, 0.0}, h);
  EXPECT_DOUBLE_EQ(m.clearance, -1.0);
  EXPECT_DOUBLE_EQ(m.t, 0.5);
  // Past an edge: nearest approach sqrt(2) * 0.5.
  m = box_segment_minimum({1.5, 1.5, -3.0}, {1.5, 1.5, 3.0}, h);
  EXPECT_DOUBLE_EQ(m.clearance, std::sqrt(0.5));
  // Cylinder, past the rim (1, 0, 1): x = 3 - 2t, z = 2 + 2t; the gap
  // (2 - 2t, 1 + 2t) is shortest at t = 1/4, length sqrt(4.5).
  const auto c = cylinder_segment_minimum({3.0, 0.0, 2.0}, {1.0, 0.0, 4.0}, 1.0, 1.0);
  EXPECT_NEAR(c.clearance, std::sqrt(4.5), 1e-12);
  EXPECT_NEAR(c.t, 0.25, 1e-6);
  const auto s = sphere_segment_minimum({-2.0, 1.5, 0.0}, {2.0, 1.5, 0.0}, 1.0);
  EXPECT_DOUBLE_EQ(s.clearance, 0.5);
  EXPECT_DOUBLE_EQ(s.t, 0.5);
}

TEST(QuadraticRoots, CancellationFree) {
  double t1 = 0, t2 = 0;
  // t^2 - 2e8 t + 1 = 0: roots 1e8 +- sqrt(1e16 - 1), small root ~ 5e-9.
  ASSERT_TRUE(quadratic_roots(1.0, -1e8, 1.0, t1, t2));
  EXPECT_NEAR(t1, 5e-9, 1e-20);
  EXPECT_NEAR(t2, 2e8, 1e-6);
  EXPECT_FALSE(quadratic_roots(1.0, 0.0, 1.0, t1, t2));
}

}  // namespace
}  // namespace autotrans::scenario::geometry
