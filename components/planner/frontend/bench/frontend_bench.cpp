// frontend_bench: search times of the kinodynamic A* on random-box scenes (fixed seed).
// Usage: frontend_bench [scenes=20] [seed=1] [boxes=25] [weight=W] [pos_res=R] [vel_res=V]
//                       [tau=T] [samples=N] [lambda=L] [a_max=A]
// Scene: 20 m x 8 m x 3 m corridor, floor and ceiling solid, random boxes (0.3..1.2 m wide,
// partly full height), start (1, 0, 1) -> goal (19, 0, 1) at rest.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "../tests/analytic_fields.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"

namespace {

using autotrans::planner::KinodynamicAstar;
using autotrans::planner::KinodynamicAstarParams;
using autotrans::planner::test::AnalyticField;

double arg_value(int argc, char** argv, const std::string& key, double fallback) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(key + "=", 0) == 0) return std::atof(arg.c_str() + key.size() + 1);
  }
  return fallback;
}

AnalyticField random_scene(std::mt19937& rng, int boxes, const Eigen::Vector3d& start,
                           const Eigen::Vector3d& goal) {
  AnalyticField field;
  field.add_box({-5, -10, -1}, {25, 10, 0}).add_box({-5, -10, 3.5}, {25, 10, 4.5});
  std::uniform_real_distribution<double> x(3.0, 17.0), y(-4.0, 4.0), size(0.3, 1.2), height(0.8, 3.5);
  for (int placed = 0; placed < boxes;) {
    const Eigen::Vector3d centre(x(rng), y(rng), 0.0);
    const Eigen::Vector3d half(0.5 * size(rng), 0.5 * size(rng), 0.0);
    const Eigen::Vector3d lo = centre - half;
    const Eigen::Vector3d hi = centre + half + Eigen::Vector3d(0, 0, height(rng));
    const bool near_ends = (centre - start).head<2>().norm() < 1.5 || (centre - goal).head<2>().norm() < 1.5;
    if (near_ends) continue;
    field.add_box(lo, hi);
    ++placed;
  }
  return field;
}

}  // namespace

int main(int argc, char** argv) {
  const int scenes = argc > 1 && std::string(argv[1]).find('=') == std::string::npos ? std::atoi(argv[1]) : 20;
  KinodynamicAstarParams params;
  params.bounds_min = {0.0, -4.0, 0.3};
  params.bounds_max = {20.0, 4.0, 2.5};
  params.heuristic_weight = arg_value(argc, argv, "weight", params.heuristic_weight);
  params.position_resolution = arg_value(argc, argv, "pos_res", params.position_resolution);
  params.velocity_resolution = arg_value(argc, argv, "vel_res", params.velocity_resolution);
  params.primitive_duration = arg_value(argc, argv, "tau", params.primitive_duration);
  params.input_samples_per_axis =
      static_cast<int>(arg_value(argc, argv, "samples", params.input_samples_per_axis));
  params.lambda_T = arg_value(argc, argv, "lambda", params.lambda_T);
  params.a_max = arg_value(argc, argv, "a_max", params.a_max);
  const int seed = static_cast<int>(arg_value(argc, argv, "seed", 1));
  const int boxes = static_cast<int>(arg_value(argc, argv, "boxes", 25));
  KinodynamicAstar planner(params);
  std::mt19937 rng(static_cast<unsigned>(seed));
  const Eigen::Vector3d start(1, 0, 1), goal(19, 0, 1);

  std::printf("scene  status            ms      expansions  shots  path_s  cost\n");
  std::vector<double> times;
  int successes = 0;
  for (int scene = 0; scene < scenes; ++scene) {
    const AnalyticField field = random_scene(rng, boxes, start, goal);
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = planner.search(start, Eigen::Vector3d::Zero(), goal, field);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(ms);
    successes += result.ok() ? 1 : 0;
    std::printf("%5d  %-16s %8.2f  %10d  %5d  %6.2f  %8.2f\n", scene, to_string(result.status), ms,
                result.expansions, result.shots_tried, result.ok() ? result.path.duration() : 0.0,
                result.ok() ? result.path.cost : 0.0);
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    std::printf("success %d/%d  time ms: median %.2f  p90 %.2f  max %.2f\n", successes, scenes,
                times[times.size() / 2], times[std::min(times.size() - 1, times.size() * 9 / 10)],
                times.back());
  }
  return 0;
}
