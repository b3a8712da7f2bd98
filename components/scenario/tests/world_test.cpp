// scenario::World over analytic obstacles: signed distance, segment clearance,
// raycasts and contacts against brute-force references written here, and the BVH
// against a linear scan.
#include "autotrans/scenario/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "geometry.hpp"
#include "sampled_minimum.hpp"

namespace autotrans::scenario {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Independent references (no code shared with src/world.cpp) ----

// Axis-aligned box [lo, hi]: outside the distance to the clamped point, inside minus
// the distance to the nearest face.
double ref_box(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  bool inside = true;
  double outside_sq = 0.0, depth = kInf;
  for (int i = 0; i < 3; ++i) {
    if (p[i] < lo[i]) {
      inside = false;
      outside_sq += (lo[i] - p[i]) * (lo[i] - p[i]);
    } else if (p[i] > hi[i]) {
      inside = false;
      outside_sq += (p[i] - hi[i]) * (p[i] - hi[i]);
    } else {
      depth = std::min({depth, p[i] - lo[i], hi[i] - p[i]});
    }
  }
  return inside ? -depth : std::sqrt(outside_sq);
}

Vector3d rotate_z(const Vector3d& v, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

double ref_turned(const Vector3d& p, const TurnedBox& b) {
  const Vector3d local = rotate_z(p - b.center, -b.yaw_deg * std::numbers::pi / 180.0);
  return ref_box(local, -0.5 * b.size, 0.5 * b.size);
}

double ref_cylinder(const Vector3d& p, const Cylinder& c) {
  const double rho = std::hypot(p.x() - c.center.x(), p.y() - c.center.y());
  const bool in_radius = rho <= c.radius, in_height = p.z() >= c.z_min && p.z() <= c.z_max;
  if (in_radius && in_height) {
    return -std::min({c.radius - rho, p.z() - c.z_min, c.z_max - p.z()});
  }
  const double radial = std::max(rho - c.radius, 0.0);
  const double vertical = std::max({c.z_min - p.z(), p.z() - c.z_max, 0.0});
  return std::hypot(radial, vertical);
}

double ref_sphere(const Vector3d& p, const Sphere& s) { return (p - s.center).norm() - s.radius; }

double ref_obstacle(const Vector3d& p, const Obstacle& o) {
  if (const auto* b = std::get_if<AxisAlignedBox>(&o)) return ref_box(p, b->min, b->max);
  if (const auto* t = std::get_if<TurnedBox>(&o)) return ref_turned(p, *t);
  if (const auto* c = std::get_if<Cylinder>(&o)) return ref_cylinder(p, *c);
  if (const auto* s = std::get_if<Sphere>(&o)) return ref_sphere(p, *s);
  return kInf;
}

// Outside the bounds is solid.
double ref_bounds(const Vector3d& p, const Bounds& b) { return -ref_box(p, b.min, b.max); }

double ref_signed_distance(const Scenario& s, const Vector3d& p) {
  double best = ref_bounds(p, s.bounds);
  for (const Obstacle& o : s.obstacles) best = std::min(best, ref_obstacle(p, o));
  return best;
}

using test_support::sampled_minimum;

// Each solid's sd is convex along a segment (the bounds' is concave), so sample each
// separately and take the minimum.
double ref_segment_clearance(const Scenario& s, const Vector3d& a, const Vector3d& b) {
  const auto point = [&](double t) { return Vector3d(a + t * (b - a)); };
  double best = sampled_minimum([&](double t) { return ref_bounds(point(t), s.bounds); });
  for (const Obstacle& o : s.obstacles) {
    best = std::min(best, sampled_minimum([&](double t) { return ref_obstacle(point(t), o); }));
  }
  return best;
}

// The test scene: every kind, turned boxes at two yaws, two overlapping solids.
Scenario scene() {
  Scenario s;
  s.name = "world-test";
  s.bounds = {{-5.0, -5.0, 0.0}, {15.0, 5.0, 4.0}};
  s.start.payload = {0.0, 0.0, 1.0};
  s.goal.payload = {14.0, 0.0, 1.0};
  s.obstacles.push_back(AxisAlignedBox{{1.0, -1.0, 0.0}, {2.0, 1.0, 2.0}});       // 0
  s.obstacles.push_back(TurnedBox{{5.0, 1.0, 1.5}, {0.6, 1.2, 3.0}, 30.0});       // 1
  s.obstacles.push_back(Cylinder{{3.0, -2.0}, 0.4, 0.5, 2.5});                    // 2
  s.obstacles.push_back(Sphere{{8.0, 0.0, 2.0}, 0.7});                            // 3
  s.obstacles.push_back(TurnedBox{{10.0, -2.0, 1.0}, {1.0, 2.0, 0.5}, -75.0});    // 4
  s.obstacles.push_back(AxisAlignedBox{{12.0, 2.0, 1.0}, {13.0, 4.0, 3.0}});      // 5
  s.obstacles.push_back(Sphere{{12.5, 2.0, 3.0}, 0.5});                           // 6, overlaps 5
  s.obstacles.push_back(Cylinder{{6.0, -3.5}, 0.3, 0.0, 4.0});                    // 7
  return s;
}

TEST(WorldSignedDistance, EqualsBruteForceOnRandomPoints) {
  const Scenario s = scene();
  const World world(s);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-6.0, 16.0), uy(-6.0, 6.0), uz(-1.0, 5.0), unit(-1.0, 1.0);
  int inside = 0, outside_bounds = 0;
  for (int i = 0; i < 4000; ++i) {
    Vector3d p(ux(rng), uy(rng), uz(rng));
    if (i % 2 == 1) {
      // Near an obstacle, so that interiors and surfaces are well covered.
      const Obstacle& o = s.obstacles[static_cast<std::size_t>(i / 2) % s.obstacles.size()];
      Vector3d c = Vector3d::Zero();
      if (const auto* b = std::get_if<AxisAlignedBox>(&o)) c = 0.5 * (b->min + b->max);
      if (const auto* t = std::get_if<TurnedBox>(&o)) c = t->center;
      if (const auto* y = std::get_if<Cylinder>(&o)) c = {y->center.x(), y->center.y(), 0.5 * (y->z_min + y->z_max)};
      if (const auto* e = std::get_if<Sphere>(&o)) c = e->center;
      p = c + 1.5 * Vector3d(unit(rng), unit(rng), unit(rng));
    }
    const double expected = ref_signed_distance(s, p);
    ASSERT_NEAR(world.signed_distance(p), expected, 1e-12) << "p " << p.transpose();
    if (expected < 0.0 && ref_bounds(p, s.bounds) > 0.0) ++inside;
    if (ref_bounds(p, s.bounds) < 0.0) ++outside_bounds;
  }
  EXPECT_GT(inside, 150);
  EXPECT_GT(outside_bounds, 100);
}

TEST(WorldSignedDistance, HandComputedValues) {
  const World world(scene());
  EXPECT_NEAR(world.signed_distance({0.0, 0.0, 1.0}), 1.0, 1e-15);   // box 0 face at x = 1
  EXPECT_NEAR(world.signed_distance({1.5, 0.0, 1.0}), -0.5, 1e-15);  // inside box 0
  EXPECT_NEAR(world.signed_distance({0.0, 0.0, 0.25}), 0.25, 1e-15); // floor of the bounds
  EXPECT_NEAR(world.signed_distance({0.0, 0.0, -0.5}), -0.5, 1e-15); // below the bounds
  EXPECT_NEAR(world.signed_distance({-6.0, -6.0, 2.0}), -std::sqrt(2.0), 1e-15);  // outside an edge
  // Turned box 1: 0.2 beyond its +x face along its own x axis.
  const Vector3d ex = rotate_z({1.0, 0.0, 0.0}, std::numbers::pi / 6.0);
  EXPECT_NEAR(world.signed_distance(Vector3d(5.0, 1.0, 1.5) + 0.5 * ex), 0.2, 1e-12);
  EXPECT_NEAR(world.signed_distance(Vector3d(5.0, 1.0, 1.5) + 0.1 * ex), -0.2, 1e-12);
  EXPECT_NEAR(world.signed_distance({8.0, 0.0, 2.5}), -0.2, 1e-15);  // inside sphere 3
  EXPECT_NEAR(world.signed_distance({3.0, -1.5, 1.5}), 0.1, 1e-15);  // beside cylinder 2
}

TEST(WorldSegmentClearance, EqualsDenseSamplingMinimum) {
  const Scenario s = scene();
  const World world(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-5.5, 15.5), uy(-5.5, 5.5), uz(-0.5, 4.5), unit(-1.0, 1.0);
  int negative = 0;
  for (int i = 0; i < 400; ++i) {
    Vector3d a(ux(rng), uy(rng), uz(rng)), b;
    if (i % 3 == 0) {
      b = a + 2.0 * Vector3d(unit(rng), unit(rng), unit(rng));  // short
    } else {
      b = Vector3d(ux(rng), uy(rng), uz(rng));  // long, crossing the scene
    }
    const double expected = ref_segment_clearance(s, a, b);
    const double got = world.segment_clearance(a, b);
    ASSERT_NEAR(got, expected, 1e-6) << "a " << a.transpose() << " b " << b.transpose();
    EXPECT_LE(got, expected + 1e-9);
    EXPECT_LE(got, std::min(world.signed_distance(a), world.signed_distance(b)) + 1e-12);
    if (expected < 0.0) ++negative;
  }
  EXPECT_GT(negative, 100);
  // A point segment is the signed distance.
  EXPECT_NEAR(world.segment_clearance({0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}), 1.0, 1e-15);
  // Through box 0 along x at its centre: depth 0.5.
  EXPECT_NEAR(world.segment_clearance({0.0, 0.0, 1.0}, {3.0, 0.0, 1.0}), -0.5, 1e-15);
}

// ---- Raycasts ----

TEST(WorldRaycast, AnalyticDistances) {
  const World world(scene());
  const auto cast = [&](const Vector3d& o, const Vector3d& d) {
    const auto t = world.raycast(o, d.normalized(), 100.0);
    EXPECT_TRUE(t.has_value()) << o.transpose() << " -> " << d.transpose();
    return t.value_or(-1.0);
  };
  EXPECT_NEAR(cast({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}), 1.0, 1e-9);                   // box 0, -x face
  EXPECT_NEAR(cast({8.0, -3.0, 2.3}, {0.0, 1.0, 0.0}), 3.0 - std::sqrt(0.4), 1e-9); // sphere 3, chord
  EXPECT_NEAR(cast({3.0, -4.5, 1.0}, {0.0, 1.0, 0.0}), 2.1, 1e-9);                  // cylinder 2 side
  EXPECT_NEAR(cast({3.1, -2.1, 3.5}, {0.0, 0.0, -1.0}), 1.0, 1e-9);                 // cylinder 2 top cap
  // Turned box 1 (yaw 30 degrees, half sizes 0.3, 0.6, 1.5), along its own axes.
  const Vector3d c(5.0, 1.0, 1.5);
  const Vector3d ex = rotate_z({1.0, 0.0, 0.0}, std::numbers::pi / 6.0);
  const Vector3d ey = rotate_z({0.0, 1.0, 0.0}, std::numbers::pi / 6.0);
  EXPECT_NEAR(cast(c - 3.0 * ex, ex), 2.7, 1e-9);
  EXPECT_NEAR(cast(c + 2.0 * ey, -ey), 1.4, 1e-9);
  // Bounds: x = -5, z = 4, a slanted ray to the ceiling, and y = 5.
  EXPECT_NEAR(cast({0.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}), 5.0, 1e-9);
  EXPECT_NEAR(cast({0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}), 3.0, 1e-9);
  EXPECT_NEAR(cast({0.0, 0.0, 1.0}, {-0.6, 0.0, 0.8}), 3.75, 1e-9);
  EXPECT_NEAR(cast({0.0, 3.0, 1.0}, {0.0, 1.0, 0.0}), 2.0, 1e-9);
  EXPECT_NEAR(cast({0.0, 0.0, 1.0}, {0.0, 0.0, -1.0}), 1.0, 1e-9);
}

TEST(WorldRaycast, InsideASolidIsZero) {
  const World world(scene());
  const Vector3d x(1.0, 0.0, 0.0);
  EXPECT_EQ(world.raycast({1.5, 0.0, 1.0}, x, 10.0), std::optional<double>(0.0));   // box 0
  EXPECT_EQ(world.raycast({5.0, 1.0, 1.5}, x, 10.0), std::optional<double>(0.0));   // turned box 1
  EXPECT_EQ(world.raycast({3.0, -2.0, 1.0}, x, 10.0), std::optional<double>(0.0));  // cylinder 2
  EXPECT_EQ(world.raycast({8.0, 0.3, 2.0}, x, 10.0), std::optional<double>(0.0));   // sphere 3
  EXPECT_EQ(world.raycast({0.0, 0.0, -1.0}, {0.0, 0.0, 1.0}, 10.0), std::optional<double>(0.0));  // below bounds
  EXPECT_EQ(world.raycast({1.0, 0.0, 1.0}, -x, 10.0), std::optional<double>(0.0));  // on box 0's face
}

TEST(WorldRaycast, BeyondMaxRangeIsNullopt) {
  const World world(scene());
  const Vector3d o(0.0, 0.0, 1.0), x(1.0, 0.0, 0.0);
  EXPECT_FALSE(world.raycast(o, x, 0.999).has_value());
  const auto at = world.raycast(o, x, 1.0);
  ASSERT_TRUE(at.has_value());
  EXPECT_NEAR(*at, 1.0, 1e-12);
  EXPECT_FALSE(world.raycast({0.0, 3.0, 1.0}, {0.0, 1.0, 0.0}, 1.5).has_value());  // bounds at 2
  EXPECT_FALSE(world.raycast(o, x, -1.0).has_value());
  EXPECT_EQ(world.raycast(o, x, 0.0), std::nullopt);
}

// Sphere tracing on the reference signed distance: never steps past a surface, so
// it converges to the first hit from outside.
std::optional<double> sphere_trace(const Scenario& s, const Vector3d& o, const Vector3d& d) {
  double t = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double sd = ref_signed_distance(s, o + t * d);
    if (sd < 1e-11) return t;
    t += sd;
  }
  return std::nullopt;  // grazing: too slow to converge
}

TEST(WorldRaycast, RandomRaysAgreeWithSphereTracing) {
  const Scenario s = scene();
  const World world(s);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-4.9, 14.9), uy(-4.9, 4.9), uz(0.1, 3.9);
  std::normal_distribution<double> n(0.0, 1.0);
  int compared = 0, obstacle_hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d o(ux(rng), uy(rng), uz(rng));
    if (ref_signed_distance(s, o) <= 0.0) continue;
    Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
    if (i % 4 == 0) d = Vector3d::Unit(i % 12 / 4) * (i % 8 == 0 ? 1.0 : -1.0);
    if (i % 4 == 1) d = Vector3d(n(rng), n(rng), 0.0).normalized();
    const auto traced = sphere_trace(s, o, d);
    if (!traced) continue;
    const auto got = world.raycast(o, d, 100.0);
    ASSERT_TRUE(got.has_value());
    ASSERT_NEAR(*got, *traced, 1e-6) << "o " << o.transpose() << " d " << d.transpose();
    // The hit point is on a surface.
    EXPECT_NEAR(ref_signed_distance(s, o + *got * d), 0.0, 1e-9);
    ++compared;
    if (ref_bounds(o + *got * d, s.bounds) > 1e-9) ++obstacle_hits;
  }
  EXPECT_GT(compared, 1500);
  EXPECT_GT(obstacle_hits, 150);
}

// ---- Contacts ----

TEST(WorldContact, SphereContactNamesObstacleDepthAndPoint) {
  const World world(scene());
  auto contact = world.sphere_contact({3.0, -1.5, 1.5}, 0.3);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 2 (cylinder)");
  EXPECT_NEAR(contact->depth, 0.2, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(3.0, -1.6, 1.5)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(world.sphere_contact({3.0, -1.5, 1.5}, 0.05).has_value());

  contact = world.sphere_contact({0.0, 0.0, 0.1}, 0.2);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "bounds");
  EXPECT_NEAR(contact->depth, 0.1, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(0.0, 0.0, 0.0)).norm(), 0.0, 1e-12);

  // Centre inside sphere 3: the point is the centre itself.
  contact = world.sphere_contact({8.0, 0.0, 2.5}, 0.1);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 3 (sphere)");
  EXPECT_NEAR(contact->depth, 0.3, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(8.0, 0.0, 2.5)).norm(), 0.0, 1e-15);

  // Turned box 1, 0.05 beyond its +x face.
  const Vector3d c(5.0, 1.0, 1.5);
  const Vector3d ex = rotate_z({1.0, 0.0, 0.0}, std::numbers::pi / 6.0);
  contact = world.sphere_contact(c + 0.35 * ex, 0.1);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 1 (box)");
  EXPECT_NEAR(contact->depth, 0.05, 1e-12);
  EXPECT_NEAR((contact->point - (c + 0.3 * ex)).norm(), 0.0, 1e-12);

  // Inside both box 5 and sphere 6: the sphere reaches deeper (0.2764 against 0.1).
  const Vector3d p(12.5, 2.2, 2.9);
  contact = world.sphere_contact(p, 0.01);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 6 (sphere)");
  EXPECT_NEAR(contact->depth, 0.5 - std::sqrt(0.05) + 0.01, 1e-12);
  // Nearest-face point of the flight volume when the bounds are nearest.
  contact = world.sphere_contact({-4.9, 0.0, 2.0}, 0.3);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "bounds");
  EXPECT_NEAR(contact->depth, 0.2, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(-5.0, 0.0, 2.0)).norm(), 0.0, 1e-12);
}

TEST(WorldContact, SegmentContactNamesObstacleDepthAndPoint) {
  const World world(scene());
  // Through cylinder 2's axis: depth 0.4, point on the axis.
  auto contact = world.segment_contact({3.0, -3.0, 1.5}, {3.0, -1.0, 1.5});
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 2 (cylinder)");
  EXPECT_NEAR(contact->depth, 0.4, 1e-9);
  EXPECT_NEAR((contact->point - Vector3d(3.0, -2.0, 1.5)).norm(), 0.0, 1e-6);
  // A capsule of radius 0.2 passing 0.1 from it.
  contact = world.segment_contact({2.5, -3.0, 1.5}, {2.5, -1.0, 1.5}, 0.2);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 2 (cylinder)");
  EXPECT_NEAR(contact->depth, 0.1, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(2.6, -2.0, 1.5)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(world.segment_contact({2.5, -3.0, 1.5}, {2.5, -1.0, 1.5}, 0.05).has_value());
  // Along turned box 1's x axis: depth 0.3 at its centre.
  const Vector3d c(5.0, 1.0, 1.5);
  const Vector3d ex = rotate_z({1.0, 0.0, 0.0}, std::numbers::pi / 6.0);
  contact = world.segment_contact(c - 2.0 * ex, c + 2.0 * ex);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "obstacle 1 (box)");
  EXPECT_NEAR(contact->depth, 0.3, 1e-12);
  EXPECT_NEAR((contact->point - c).norm(), 0.0, 1e-9);
  // Leaving the bounds through the ceiling by 0.5.
  contact = world.segment_contact({0.0, 0.0, 1.0}, {0.0, 0.0, 4.5});
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle, "bounds");
  EXPECT_NEAR(contact->depth, 0.5, 1e-12);
  EXPECT_NEAR((contact->point - Vector3d(0.0, 0.0, 4.5)).norm(), 0.0, 1e-12);
  // Free segment.
  EXPECT_FALSE(world.segment_contact({-3.0, 0.0, 1.0}, {-3.0, 3.0, 2.0}, 0.1).has_value());
}

TEST(WorldContact, CopiesShareGeometryAndScenario) {
  const World world(scene());
  const World copy = world;
  EXPECT_EQ(copy.scenario(), scene());
  EXPECT_EQ(copy.octomap_leaf_count(), 0u);
  EXPECT_EQ(copy.signed_distance({0.0, 0.0, 1.0}), world.signed_distance({0.0, 0.0, 1.0}));
}

TEST(WorldConstruction, InvalidScenarioThrows) {
  Scenario s = scene();
  s.obstacles.push_back(Sphere{{0.0, 0.0, 0.0}, 0.0});
  try {
    const World world(s);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "obstacles[8].sphere.radius");
  }
}

TEST(WorldConcurrency, ParallelQueriesEqualSequentialOnes) {
  const World world(scene());
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ux(-4.9, 14.9), uy(-4.9, 4.9), uz(0.1, 3.9);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kQueries = 2000;
  std::vector<Vector3d> points, directions;
  for (int i = 0; i < kQueries; ++i) {
    points.emplace_back(ux(rng), uy(rng), uz(rng));
    directions.push_back(Vector3d(n(rng), n(rng), n(rng)).normalized());
  }
  const auto run = [&](std::vector<double>& out) {
    out.clear();
    for (int i = 0; i < kQueries; ++i) {
      const auto k = static_cast<std::size_t>(i);
      out.push_back(world.signed_distance(points[k]));
      out.push_back(world.segment_clearance(points[k], points[k] + directions[k]));
      out.push_back(world.raycast(points[k], directions[k], 50.0).value_or(-1.0));
    }
  };
  std::vector<double> sequential;
  run(sequential);
  std::vector<std::vector<double>> results(4);
  std::vector<std::thread> threads;
  const World copy = world;  // copies share the geometry
  for (auto& result : results) threads.emplace_back([&run, &result]() { run(result); });
  for (auto& thread : threads) thread.join();
  for (const auto& result : results) ASSERT_EQ(result, sequential);
  EXPECT_EQ(copy.raycast(points[0], directions[0], 50.0).value_or(-1.0), sequential[2]);
}

// ---- BVH against a linear scan ----

// Linear scan with the per-solid formulas of geometry.hpp, every obstacle visited.
struct LinearScan {
  const Scenario& s;

  // Obstacle in local frame: centre, rotation (radians) and kind.
  template <class F>
  double over_obstacles(const F& f) const {
    double best = kInf;
    for (const Obstacle& o : s.obstacles) best = std::min(best, f(o));
    return best;
  }

  double signed_distance(const Vector3d& p) const {
    return std::min(ref_bounds(p, s.bounds), over_obstacles([&](const Obstacle& o) { return ref_obstacle(p, o); }));
  }

  double segment_clearance(const Vector3d& a, const Vector3d& b) const {
    const double bounds = std::min(ref_bounds(a, s.bounds), ref_bounds(b, s.bounds));
    return std::min(bounds, over_obstacles([&](const Obstacle& o) {
      if (const auto* x = std::get_if<AxisAlignedBox>(&o)) {
        const Vector3d c = 0.5 * (x->min + x->max), h = 0.5 * (x->max - x->min);
        return geometry::box_segment_minimum(a - c, b - c, h).clearance;
      }
      if (const auto* t = std::get_if<TurnedBox>(&o)) {
        const double yaw = -t->yaw_deg * std::numbers::pi / 180.0;
        return geometry::box_segment_minimum(rotate_z(a - t->center, yaw), rotate_z(b - t->center, yaw),
                                             0.5 * t->size).clearance;
      }
      if (const auto* y = std::get_if<Cylinder>(&o)) {
        const Vector3d c(y->center.x(), y->center.y(), 0.5 * (y->z_min + y->z_max));
        return geometry::cylinder_segment_minimum(a - c, b - c, y->radius, 0.5 * (y->z_max - y->z_min))
            .clearance;
      }
      const auto& e = std::get<Sphere>(o);
      return geometry::sphere_segment_minimum(a - e.center, b - e.center, e.radius).clearance;
    }));
  }

  std::optional<double> raycast(const Vector3d& o, const Vector3d& d, double max_range) const {
    if (ref_bounds(o, s.bounds) <= 0.0) return 0.0;
    double best = kInf;
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0.0) best = std::min(best, (s.bounds.max[i] - o[i]) / d[i]);
      if (d[i] < 0.0) best = std::min(best, (s.bounds.min[i] - o[i]) / d[i]);
    }
    for (const Obstacle& item : s.obstacles) {
      double t_in = 0, t_out = 0, t = 0;
      bool meets = false;
      if (const auto* x = std::get_if<AxisAlignedBox>(&item)) {
        meets = geometry::box_ray_interval(o - 0.5 * (x->min + x->max), d, 0.5 * (x->max - x->min), t_in, t_out);
      } else if (const auto* b = std::get_if<TurnedBox>(&item)) {
        const double yaw = -b->yaw_deg * std::numbers::pi / 180.0;
        meets = geometry::box_ray_interval(rotate_z(o - b->center, yaw), rotate_z(d, yaw), 0.5 * b->size,
                                           t_in, t_out);
      } else if (const auto* y = std::get_if<Cylinder>(&item)) {
        const Vector3d c(y->center.x(), y->center.y(), 0.5 * (y->z_min + y->z_max));
        meets = geometry::cylinder_ray_interval(o - c, d, y->radius, 0.5 * (y->z_max - y->z_min), t_in, t_out);
      } else if (const auto* e = std::get_if<Sphere>(&item)) {
        meets = geometry::sphere_ray_interval(o - e->center, d, e->radius, t_in, t_out);
      }
      if (meets && geometry::first_hit(t_in, t_out, t)) best = std::min(best, t);
    }
    if (best > max_range) return std::nullopt;
    return best;
  }
};

TEST(WorldBvh, EqualsLinearScanOn200RandomObstacles) {
  std::mt19937 rng(200);
  std::uniform_real_distribution<double> ux(0.0, 40.0), uy(0.0, 40.0), uz(0.0, 10.0), size(0.1, 2.0),
      yaw(-180.0, 180.0);
  Scenario s;
  s.name = "bvh";
  s.bounds = {{0.0, 0.0, 0.0}, {40.0, 40.0, 10.0}};
  s.start.payload = {0.05, 0.05, 0.05};
  s.goal.payload = {39.9, 39.9, 9.9};
  for (int i = 0; i < 200; ++i) {
    const Vector3d c(ux(rng), uy(rng), uz(rng));
    switch (i % 4) {
      case 0: {
        const Vector3d h(size(rng), size(rng), size(rng));
        s.obstacles.push_back(AxisAlignedBox{c - 0.5 * h, c + 0.5 * h});
        break;
      }
      case 1:
        s.obstacles.push_back(TurnedBox{c, {size(rng), size(rng), size(rng)}, yaw(rng)});
        break;
      case 2: {
        const double h = size(rng);
        s.obstacles.push_back(Cylinder{{c.x(), c.y()}, 0.5 * size(rng), c.z() - h, c.z() + h});
        break;
      }
      default:
        s.obstacles.push_back(Sphere{c, 0.5 * size(rng)});
    }
  }
  const World world(s);
  const LinearScan linear{s};
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int obstacle_rays = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vector3d p(ux(rng), uy(rng), uz(rng));
    ASSERT_NEAR(world.signed_distance(p), linear.signed_distance(p), 1e-12) << p.transpose();
    const Vector3d q = p + (i % 2 == 0 ? 1.0 : 8.0) * Vector3d(unit(rng), unit(rng), unit(rng));
    ASSERT_NEAR(world.segment_clearance(p, q), linear.segment_clearance(p, q), 1e-12)
        << p.transpose() << " -> " << q.transpose();
    // Random directions, directions along an axis and horizontal ones (zero
    // components make the slab test's 1/d infinite).
    Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
    if (i % 3 == 0) d = Vector3d::Unit(i % 9 / 3) * (i % 2 == 0 ? 1.0 : -1.0);
    if (i % 3 == 1) d = Vector3d(n(rng), n(rng), 0.0).normalized();
    const auto got = world.raycast(p, d, 20.0);
    const auto expected = linear.raycast(p, d, 20.0);
    ASSERT_EQ(got.has_value(), expected.has_value()) << p.transpose() << " d " << d.transpose();
    if (got) {
      ASSERT_NEAR(*got, *expected, 1e-12) << p.transpose() << " d " << d.transpose();
      if (*got > 0.0 && ref_bounds(p + *got * d, s.bounds) > 1e-9) ++obstacle_rays;
    }
  }
  EXPECT_GT(obstacle_rays, 100);
}

// The tiled image raycast answers exactly what raycast() answers ray by ray: from
// many poses, over a frame wide enough to hold partial tiles (37 x 23 rays), in the
// scene with every kind of solid and among 200 random obstacles.
TEST(WorldRaycastImage, EqualsRayByRayRaycast) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kWidth = 37, kHeight = 23;
  Scenario crowded;
  crowded.name = "crowded";
  crowded.bounds = {{0.0, 0.0, 0.0}, {20.0, 20.0, 6.0}};
  crowded.start.payload = {0.5, 0.5, 0.5};
  crowded.goal.payload = {19.5, 19.5, 5.5};
  for (int i = 0; i < 200; ++i) {
    const Vector3d c(20 * unit(rng), 20 * unit(rng), 6 * unit(rng));
    if (i % 3 == 0) crowded.obstacles.push_back(Sphere{c, 0.1 + 0.5 * unit(rng)});
    if (i % 3 == 1) crowded.obstacles.push_back(TurnedBox{c, Vector3d(0.2, 0.8, 1.5), 360 * unit(rng)});
    if (i % 3 == 2) crowded.obstacles.push_back(Cylinder{Vector2d(c.x(), c.y()), 0.2, 0.0, 3.0});
  }
  int compared = 0, hits = 0;
  for (const Scenario& s : {scene(), crowded}) {
    const World world(s);
    const Vector3d lo = s.bounds.min, extent = s.bounds.max - s.bounds.min;
    std::vector<Vector3d> rays(kWidth * kHeight);
    std::vector<double> depth;
    for (int pose = 0; pose < 40; ++pose) {
      const Vector3d origin = lo + extent.cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
      const double yaw = 2 * std::numbers::pi * unit(rng), pitch = unit(rng) - 0.5;
      for (int v = 0; v < kHeight; ++v) {
        for (int u = 0; u < kWidth; ++u) {
          const double a = yaw + 1.4 * (u - kWidth / 2.0) / kWidth, e = pitch + 1.0 * (v - kHeight / 2.0) / kHeight;
          rays[static_cast<std::size_t>(v * kWidth + u)] =
              Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        }
      }
      const double range = 2.0 + 8.0 * unit(rng);
      world.raycast_image(origin, rays, kWidth, range, depth);
      ASSERT_EQ(depth.size(), rays.size());
      for (std::size_t k = 0; k < rays.size(); ++k) {
        const double expected = world.raycast(origin, rays[k], range).value_or(-1.0);
        ASSERT_EQ(depth[k], expected) << s.name << " pose " << pose << " ray " << k;
        ++compared;
        hits += expected > 0.0;
      }
    }
  }
  EXPECT_EQ(compared, 2 * 40 * kWidth * kHeight);
  EXPECT_GT(hits, compared / 3);
}

}  // namespace
}  // namespace autotrans::scenario
