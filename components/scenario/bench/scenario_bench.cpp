// Times World queries: a simulated depth frame (160 x 120 rays, 87 x 58 degree field
// of view like a RealSense D435, range 8 m) in a cluttered synthetic scenario and in
// the geb079 OctoMap, and the per-query cost of signed_distance and
// segment_clearance. Prints medians over frames (or batches of queries).
//
// Usage: scenario_bench [--frames N] [--octomap FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <time.h>
#include <vector>

#include "autotrans/scenario/world.hpp"

namespace {

using autotrans::scenario::World;
using Eigen::Vector3d;
// Costs are CPU time of this thread, so that other processes on a shared machine
// do not inflate them (cache effects of a busy machine still can, a little).
struct Clock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<Clock>;
  static constexpr bool is_steady = true;
  static time_point now() {
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return time_point(duration(static_cast<rep>(now.tv_sec) * 1000000000 + now.tv_nsec));
  }
};

constexpr int kWidth = 160, kHeight = 120;
constexpr double kRange = 8.0;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1))];
}

// Unit ray directions of the pinhole camera in its own frame: x forward, y left, z up.
std::vector<Vector3d> camera_rays() {
  const double deg = std::numbers::pi / 180.0;
  const double fx = 0.5 * kWidth / std::tan(0.5 * 87.0 * deg);
  const double fy = 0.5 * kHeight / std::tan(0.5 * 58.0 * deg);
  std::vector<Vector3d> rays;
  rays.reserve(kWidth * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double left = -(u + 0.5 - 0.5 * kWidth) / fx;
      const double up = -(v + 0.5 - 0.5 * kHeight) / fy;
      rays.push_back(Vector3d(1.0, left, up).normalized());
    }
  }
  return rays;
}

struct Pose {
  Vector3d position;
  double yaw;
};

// Free camera positions (at least 0.3 m from any solid) inside a box.
std::vector<Pose> free_poses(const World& world, const Vector3d& lo, const Vector3d& hi, int count,
                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Pose> poses;
  while (static_cast<int>(poses.size()) < count) {
    const Vector3d p = lo + (hi - lo).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    if (world.signed_distance(p) < 0.3) continue;
    poses.push_back({p, 2.0 * std::numbers::pi * unit(rng)});
  }
  return poses;
}

struct FrameStats {
  double median_ms, p90_ms, baseline_median_ms, hit_fraction, mean_depth;
  long mismatches;  // rays where the image raycast and the ray-by-ray one differ (must be 0)
};

FrameStats time_frames(const World& world, const std::vector<Pose>& poses) {
  const std::vector<Vector3d> rays = camera_rays();
  std::vector<double> depth(rays.size()), single(rays.size());
  std::vector<Vector3d> turned(rays.size());
  std::vector<double> times, baseline_times;
  double hits = 0.0, depth_sum = 0.0;
  long mismatches = 0;
  for (const Pose& pose : poses) {
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    for (std::size_t k = 0; k < rays.size(); ++k) {
      const Vector3d& r = rays[k];
      turned[k] = Vector3d(c * r.x() - s * r.y(), s * r.x() + c * r.y(), r.z());
    }
    auto start = Clock::now();
    world.raycast_image(pose.position, turned, kWidth, kRange, depth);
    times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    // Baseline, side by side: the same rays one by one through the BVH.
    start = Clock::now();
    for (std::size_t k = 0; k < rays.size(); ++k) single[k] = world.raycast(pose.position, turned[k], kRange).value_or(-1.0);
    baseline_times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    for (std::size_t k = 0; k < rays.size(); ++k) {
      mismatches += depth[k] != single[k];
      if (depth[k] >= 0.0) {
        hits += 1.0;
        depth_sum += depth[k];
      }
    }
  }
  const double rays_total = static_cast<double>(rays.size() * poses.size());
  return {median(times), percentile(times, 0.9), median(baseline_times), hits / rays_total,
          depth_sum / std::max(hits, 1.0), mismatches};
}

// Median cost per query in microseconds, over batches of 1000 queries.
template <class Query>
double per_query_us(int batches, const Query& query) {
  std::vector<double> times;
  volatile double sink = 0.0;
  for (int b = 0; b < batches; ++b) {
    const auto start = Clock::now();
    double sum = 0.0;
    for (int k = 0; k < 1000; ++k) sum += query(b * 1000 + k);
    sink = sink + sum;
    times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count() / 1000.0);
  }
  return median(times);
}

void report_queries(const char* label, const World& world, const Vector3d& lo, const Vector3d& hi,
                    std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr int kBatches = 50;
  std::vector<Vector3d> points, tops;
  for (int k = 0; k < kBatches * 1000; ++k) {
    const Vector3d p = lo + (hi - lo).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    points.push_back(p);
    // A cable: 0.668 m, leaning up to about 30 degrees from vertical.
    Vector3d lean(0.3 * normal(rng), 0.3 * normal(rng), 1.0);
    tops.push_back(p + 0.668 * lean.normalized());
  }
  const double sd_us = per_query_us(kBatches, [&](int k) { return world.signed_distance(points[k]); });
  const double seg_us =
      per_query_us(kBatches, [&](int k) { return world.segment_clearance(points[k], tops[k]); });
  std::printf("%-10s signed_distance %.3f us/query, segment_clearance (0.668 m cable) %.3f us/query\n",
              label, sd_us, seg_us);
}

World cluttered_world(std::mt19937_64& rng) {
  using namespace autotrans::scenario;
  Scenario scenario;
  scenario.name = "bench-clutter";
  scenario.bounds = {Vector3d(-1.0, -5.0, 0.0), Vector3d(20.0, 5.0, 3.5)};
  scenario.start = {Vector3d(0.0, 0.0, 1.0), 0.0};
  scenario.goal = {Vector3d(18.0, 0.0, 1.0), 0.0};
  std::uniform_real_distribution<double> x(1.0, 19.0), y(-4.5, 4.5), z(0.0, 3.5), unit(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    switch (k % 4) {
      case 0: {
        const Vector3d c(x(rng), y(rng), z(rng)), half(0.2 + 0.6 * unit(rng), 0.2 + 0.6 * unit(rng),
                                                      0.2 + 1.0 * unit(rng));
        scenario.obstacles.push_back(AxisAlignedBox{c - half, c + half});
        break;
      }
      case 1:
        scenario.obstacles.push_back(TurnedBox{Vector3d(x(rng), y(rng), z(rng)),
                                               Vector3d(0.3 + unit(rng), 0.3 + unit(rng), 0.5 + 2.0 * unit(rng)),
                                               360.0 * unit(rng)});
        break;
      case 2:
        scenario.obstacles.push_back(Cylinder{Eigen::Vector2d(x(rng), y(rng)), 0.1 + 0.3 * unit(rng), 0.0,
                                              1.0 + 2.5 * unit(rng)});
        break;
      default:
        scenario.obstacles.push_back(Sphere{Vector3d(x(rng), y(rng), z(rng)), 0.2 + 0.4 * unit(rng)});
    }
  }
  return World(scenario);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 200;
  std::string octomap_file = std::string(AUTOTRANS_SOURCE_DIR) + "/../shared/data/geb079.bt";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--octomap") == 0 && i + 1 < argc) {
      octomap_file = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--frames N] [--octomap FILE]\n", argv[0]);
      return 2;
    }
  }
  std::mt19937_64 rng(79);
  std::printf("depth frame %dx%d rays, fov 87x58 deg, range %.0f m, median over %d frames (thread CPU time)\n", kWidth,
              kHeight, kRange, frames);

  {
    const auto start = Clock::now();
    const World world = cluttered_world(rng);
    const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    const Vector3d lo(-1.0, -5.0, 0.0), hi(20.0, 5.0, 3.5);
    const FrameStats stats = time_frames(world, free_poses(world, lo, hi, frames, rng));
    std::printf("clutter    40 obstacles, build %.2f ms: frame median %.3f ms (p90 %.3f); ray by ray %.3f ms "
                "(%.1fx); %.0f%% rays hit within range, mean depth %.2f m, %ld mismatches\n",
                build_ms, stats.median_ms, stats.p90_ms, stats.baseline_median_ms,
                stats.baseline_median_ms / stats.median_ms, 100.0 * stats.hit_fraction, stats.mean_depth,
                stats.mismatches);
    report_queries("clutter", world, lo, hi, rng);
  }

  if (!std::filesystem::exists(octomap_file)) {
    std::printf("geb079     skipped: %s not found\n", octomap_file.c_str());
    return 0;
  }
  {
    using namespace autotrans::scenario;
    Scenario scenario;
    scenario.name = "bench-geb079";
    scenario.bounds = {Vector3d(-8.5, -8.0, -0.5), Vector3d(31.5, 8.0, 3.0)};
    scenario.start = {Vector3d(0.0, 0.0, 1.0), 0.0};
    scenario.goal = {Vector3d(0.0, 0.0, 1.0), 0.0};
    scenario.obstacles.push_back(OctomapFile{std::filesystem::absolute(octomap_file).string(), Vector3d::Zero()});
    const auto start = Clock::now();
    const World world(scenario);
    const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    const Vector3d lo(-8.0, -7.5, 0.5), hi(31.0, 7.4, 1.8);
    const FrameStats stats = time_frames(world, free_poses(world, lo, hi, frames, rng));
    std::printf("geb079     %zu leaves, load+build %.0f ms: frame median %.3f ms (p90 %.3f); ray by ray %.3f ms "
                "(%.1fx); %.0f%% rays hit within range, mean depth %.2f m, %ld mismatches\n",
                world.octomap_leaf_count(), build_ms, stats.median_ms, stats.p90_ms, stats.baseline_median_ms,
                stats.baseline_median_ms / stats.median_ms, 100.0 * stats.hit_fraction, stats.mean_depth,
                stats.mismatches);
    report_queries("geb079", world, lo, hi, rng);
  }
  return 0;
}
