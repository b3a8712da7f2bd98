// Times ESDF builds of a local region and distance + gradient queries (not a test).
//   esdf_bench [repetitions] [max_distance_m]
// Times are median wall-clock and median thread CPU time (the latter is what one core
// spends, less sensitive to other processes on a shared machine). Each repetition times a
// fresh Esdf and, right after it, Esdf::rebuild of one kept field over the same region
// (the region moves by a voxel between repetitions, as a local field does with the
// vehicle): the in-place figure and the ratio come from the same run.
// Scenes: a cluttered 20 x 20 x 3 m box/cylinder/turned-box/sphere world (fixed seed)
// and, when present, the geb079 laser map (../shared/data/geb079.bt from the source).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "autotrans/planner/esdf.hpp"

namespace {

using autotrans::planner::Esdf;
using autotrans::planner::EsdfParams;
using autotrans::planner::WorldOccupancy;
using Eigen::Vector3d;
using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double thread_cpu_milliseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

autotrans::scenario::World cluttered_world() {
  namespace sc = autotrans::scenario;
  sc::Scenario s;
  s.name = "cluttered";
  s.bounds = {Vector3d(0, 0, 0), Vector3d(20, 20, 3)};
  s.start.payload = Vector3d(1, 1, 1);
  s.goal.payload = Vector3d(19, 19, 1);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> xy(0.5, 19.5), size(0.2, 1.2), z(0.3, 2.7), yaw(0.0, 180.0);
  for (int n = 0; n < 200; ++n) {
    const double x = xy(rng), y = xy(rng);
    switch (n % 4) {
      case 0: {
        const Vector3d half(0.5 * size(rng), 0.5 * size(rng), 0.5 * size(rng) + 1.0);
        s.obstacles.push_back(sc::AxisAlignedBox{Vector3d(x, y, 1.5) - half, Vector3d(x, y, 1.5) + half});
        break;
      }
      case 1:
        s.obstacles.push_back(sc::Cylinder{Eigen::Vector2d(x, y), 0.5 * size(rng), 0.0, 3.0});
        break;
      case 2:
        s.obstacles.push_back(sc::TurnedBox{Vector3d(x, y, z(rng)), Vector3d(size(rng), size(rng), size(rng)), yaw(rng)});
        break;
      default:
        s.obstacles.push_back(sc::Sphere{Vector3d(x, y, z(rng)), 0.5 * size(rng)});
    }
  }
  return sc::World(std::move(s));
}

// Median build time of an 8 x 8 x 3 m region around `center`, its voxel count.
void time_builds(const char* scene, const WorldOccupancy& solids, const Vector3d& center, int repetitions,
                 double max_distance) {
  const Vector3d half(4.0, 4.0, 1.5);
  const EsdfParams params{0.1, max_distance};
  std::vector<double> wall, cpu, rebuild_wall, rebuild_cpu;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  Esdf kept(solids, center - half, center + half, params);
  double checksum = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    const Vector3d moved = center + Vector3d((r % 2 == 0 ? 0.1 : -0.1), 0.0, 0.0);
    auto start = Clock::now();
    double cpu_start = thread_cpu_milliseconds();
    const Esdf esdf(solids, moved - half, moved + half, params);
    cpu.push_back(thread_cpu_milliseconds() - cpu_start);
    wall.push_back(milliseconds_since(start));
    size = esdf.size();
    start = Clock::now();
    cpu_start = thread_cpu_milliseconds();
    kept.rebuild(solids, moved - half, moved + half, params);
    rebuild_cpu.push_back(thread_cpu_milliseconds() - cpu_start);
    rebuild_wall.push_back(milliseconds_since(start));
    checksum += esdf.voxel_value(size.x() / 2, size.y() / 2, size.z() / 2) -
                kept.voxel_value(size.x() / 2, size.y() / 2, size.z() / 2);
  }
  std::printf("%-10s build 8x8x3 m at 0.1 m, max_distance %.1f m (%dx%dx%d = %d voxels): median %.3f ms wall, "
              "%.3f ms CPU; fastest %.3f ms wall\n",
              scene, max_distance, size.x(), size.y(), size.z(), size.prod(), median(wall), median(cpu),
              *std::min_element(wall.begin(), wall.end()));
  std::printf("%-10s rebuild in place, same runs: median %.3f ms wall, %.3f ms CPU; fastest %.3f ms wall; "
              "fresh / in place CPU %.2fx (fields differ by %g)\n",
              scene, median(rebuild_wall), median(rebuild_cpu), *std::min_element(rebuild_wall.begin(), rebuild_wall.end()),
              median(cpu) / median(rebuild_cpu), checksum);

  const Esdf esdf(solids, center - half, center + half, params);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vector3d> points(4096);
  for (auto& p : points) p = center + half.cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
  constexpr int kQueries = 4'000'000;
  double sum = 0.0;
  Vector3d gradient, gradient_sum = Vector3d::Zero();
  const auto start = Clock::now();
  for (int n = 0; n < kQueries; ++n) {
    sum += esdf.distance(points[static_cast<std::size_t>(n) & 4095], gradient);
    gradient_sum += gradient;
  }
  const double elapsed = milliseconds_since(start);
  std::printf("%-10s distance+gradient query: %.1f ns per call (checksum %.3f)\n", scene,
              elapsed * 1e6 / kQueries, sum + gradient_sum.sum());
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  const double max_distance = argc > 2 ? std::atof(argv[2]) : EsdfParams{}.max_distance;
  const autotrans::scenario::World cluttered = cluttered_world();
  const WorldOccupancy cluttered_solids(cluttered);
  time_builds("cluttered", cluttered_solids, Vector3d(10.0, 10.0, 1.5), repetitions, max_distance);

  const std::string file = AUTOTRANS_SOURCE_DIR "/../shared/data/geb079.bt";
  if (!std::filesystem::exists(file)) {
    std::printf("geb079     skipped: no %s\n", file.c_str());
    return 0;
  }
  autotrans::scenario::Scenario s;
  s.name = "geb079";
  s.bounds = {Vector3d(-8.0, -7.6, -0.4), Vector3d(31.0, 7.5, 2.9)};
  s.start.payload = Vector3d(0.0, 0.0, 1.0);
  s.goal.payload = Vector3d(5.0, 0.0, 1.0);
  s.obstacles = {autotrans::scenario::OctomapFile{file, Vector3d::Zero()}};
  const autotrans::scenario::World geb079(std::move(s));
  const auto start = Clock::now();
  const WorldOccupancy geb079_solids(geb079);
  std::printf("geb079     WorldOccupancy (reads %zu leaves, once per world): %.1f ms\n", geb079_solids.leaf_count(),
              milliseconds_since(start));
  time_builds("geb079", geb079_solids, Vector3d(5.0, 0.0, 1.2), repetitions, max_distance);
  return 0;
}
