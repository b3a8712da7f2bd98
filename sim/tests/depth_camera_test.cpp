// Ray-cast depth agrees with analytic distances to boxes, cylinders and spheres.
#include "autotrans/sim/depth_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace autotrans;
using sim::DepthCamera;
using sim::DepthCameraParams;
using sim::DepthFrame;

namespace {

scenario::Scenario room(std::vector<scenario::Obstacle> obstacles) {
  scenario::Scenario s;
  s.name = "depth-test";
  s.bounds = {Eigen::Vector3d(-20, -20, -20), Eigen::Vector3d(20, 20, 20)};
  s.start.payload = Eigen::Vector3d(0, 0, 0);
  s.goal.payload = Eigen::Vector3d(1, 0, 0);
  s.obstacles = std::move(obstacles);
  return s;
}

DepthCameraParams exact_camera() {
  DepthCameraParams p;
  p.width = 41;  // odd: a centre pixel looks straight ahead
  p.height = 31;
  p.noise_coefficient = 0;
  p.max_range = 30;
  p.position = Eigen::Vector3d::Zero();
  return p;
}

// Range measured along the ray of pixel (u, v).
double range_at(const DepthCamera& camera, const scenario::World& world, int u, int v, const Eigen::Vector3d& at,
                const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d ray = camera.rays()[static_cast<size_t>(v * camera.params().width + u)];
  return world.raycast(at, attitude * ray, camera.params().max_range).value_or(-1);
}

}  // namespace

TEST(DepthCamera, CentrePixelSeesAWallAtItsDistance) {
  const scenario::World world(room({scenario::AxisAlignedBox{Eigen::Vector3d(3, -5, -5), Eigen::Vector3d(4, 5, 5)}}));
  DepthCamera camera(exact_camera(), 1);
  DepthFrame frame;
  camera.capture(world, Eigen::Vector3d(0, 0, 0), Eigen::Quaterniond::Identity(), frame);
  ASSERT_EQ(frame.points_xyz.size(), 3u * 41 * 31);  // every ray hits the wall
  // Every point lies on the plane x = 3 of the wall (sensor frame = world here).
  double worst = 0;
  for (size_t i = 0; i < frame.points_xyz.size(); i += 3) worst = std::max(worst, std::abs(frame.points_xyz[i] - 3.0));
  EXPECT_LT(worst, 1e-5);  // float storage
  // Centre pixel: range 3 exactly.
  EXPECT_NEAR(range_at(camera, world, 20, 15, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), 3.0, 1e-12);
}

TEST(DepthCamera, SphereAndCylinderDistancesAreAnalytic) {
  // Sphere of radius 1 at (5, 0, 0): the centre ray hits at 4. Cylinder of radius 0.5
  // about the vertical line (0, 4): a camera yawed 90 degrees looks at it from 3.5.
  const scenario::World world(room({scenario::Sphere{Eigen::Vector3d(5, 0, 0), 1.0},
                                    scenario::Cylinder{Eigen::Vector2d(0, 4), 0.5, -3, 3}}));
  DepthCamera camera(exact_camera(), 1);
  EXPECT_NEAR(range_at(camera, world, 20, 15, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()), 4.0, 1e-9);
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(range_at(camera, world, 20, 15, Eigen::Vector3d::Zero(), yawed), 3.5, 1e-9);
  // An off-centre pixel hits the sphere where |o + t d - c| = 1 (t the smaller root).
  const Eigen::Vector3d d = camera.rays()[static_cast<size_t>(12 * 41 + 23)];
  const Eigen::Vector3d c(5, 0, 0);
  const double b = d.dot(c), disc = b * b - (c.squaredNorm() - 1.0);
  ASSERT_GT(disc, 0);
  EXPECT_NEAR(range_at(camera, world, 23, 12, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()),
              b - std::sqrt(disc), 1e-9);
}

TEST(DepthCamera, PitchedCameraSeesTheFloorAtTheRightRange) {
  // Camera 1 m above a floor, pitched down 30 degrees: the centre ray meets the
  // floor after 1 / sin(30 deg) = 2 m.
  const scenario::World world(room({scenario::AxisAlignedBox{Eigen::Vector3d(-10, -10, -2), Eigen::Vector3d(10, 10, 0)}}));
  DepthCameraParams p = exact_camera();
  p.pitch = 30 * M_PI / 180;
  DepthCamera camera(p, 1);
  DepthFrame frame;
  camera.capture(world, Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity(), frame);
  const Eigen::Vector3d ray = camera.rays()[static_cast<size_t>(15 * 41 + 20)];
  EXPECT_NEAR(world.raycast(frame.sensor_position, frame.sensor_attitude * ray, 30).value_or(-1), 2.0, 1e-9);
  // Each return of a downward ray, put back into the world, lies on the floor z = 0
  // (rays above the horizon end on the far bounds).
  double worst = 0;
  int on_floor = 0;
  for (size_t i = 0; i < frame.points_xyz.size(); i += 3) {
    const Eigen::Vector3d local(frame.points_xyz[i], frame.points_xyz[i + 1], frame.points_xyz[i + 2]);
    if ((frame.sensor_attitude * local).z() >= -1e-9 || local.norm() > 9.0) continue;  // beyond the floor box
    const Eigen::Vector3d world_point = frame.sensor_position + frame.sensor_attitude * local;
    worst = std::max(worst, std::abs(world_point.z()));
    ++on_floor;
  }
  EXPECT_GT(on_floor, 41 * 31 / 2);
  EXPECT_LT(worst, 1e-5);
}

TEST(DepthCamera, RangeNoiseGrowsWithTheSquareOfRange) {
  const scenario::World world(room({scenario::AxisAlignedBox{Eigen::Vector3d(4, -20, -20), Eigen::Vector3d(5, 20, 20)}}));
  DepthCameraParams p = exact_camera();
  p.noise_coefficient = 0.005;
  DepthCamera camera(p, 3);
  DepthFrame frame;
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    camera.capture(world, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), frame);
    const size_t centre = static_cast<size_t>(15 * 41 + 20) * 3;
    const double range = Eigen::Vector3d(frame.points_xyz[centre], frame.points_xyz[centre + 1],
                                         frame.points_xyz[centre + 2]).norm();
    sum += range;
    sum2 += range * range;
    ++n;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 4.0, 0.02);
  EXPECT_NEAR(sigma / (0.005 * 16), 1.0, 0.15);
}
