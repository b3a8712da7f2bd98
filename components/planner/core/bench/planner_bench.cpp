// planner_bench: plan time and success rate of the Planner (L-BFGS backend) over
// fixed-seed random-box scenes (the paper's "12 random squares" scene, Table I).
//
//   planner_bench [--scenes N] [--boxes B] [--seed S] [--config config/planner.yaml]
//                 [--set key=value]... [--verbose 1]
//
// Scene k: bounds [-1, 11] x [-4, 4] x [0, 3] m, start (0, 0, 1), goal (10, 0, 1), B
// axis-aligned boxes with footprint edges 0.4..1.0 m and tops 1.5..3 m, centres uniform
// in [2, 8] x [-3, 3] (seed S + k). Reports the median and 95th percentile of
// time_ms.total (front end + back end + the independent checks), of front end + back end
// alone, the thread CPU time of plan() (what the wall times would be on an idle machine),
// and of time_ms.map (ESDF build, not part of the plan time), plus the success rate
// (status ok, i.e. the independent check accepted the trajectory).
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "autotrans/planner/planner.hpp"

namespace {

using autotrans::planner::PlanOutcome;
using autotrans::planner::Planner;
using autotrans::planner::PlannerParams;
namespace scenario = autotrans::scenario;

scenario::Scenario random_boxes(unsigned seed, int boxes) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  scenario::Scenario s;
  s.name = "random-boxes-" + std::to_string(seed);
  s.seed = seed;
  s.bounds = {Eigen::Vector3d(-1.0, -4.0, 0.0), Eigen::Vector3d(11.0, 4.0, 3.0)};
  s.start.payload = Eigen::Vector3d(0.0, 0.0, 1.0);
  s.goal.payload = Eigen::Vector3d(10.0, 0.0, 1.0);
  for (int k = 0; k < boxes; ++k) {
    const Eigen::Vector2d centre(2.0 + 6.0 * unit(rng), -3.0 + 6.0 * unit(rng));
    const Eigen::Vector2d half(0.2 + 0.3 * unit(rng), 0.2 + 0.3 * unit(rng));
    const double top = 1.5 + 1.5 * unit(rng);
    s.obstacles.push_back(scenario::AxisAlignedBox{
        {centre.x() - half.x(), centre.y() - half.y(), 0.0},
        {centre.x() + half.x(), centre.y() + half.y(), top}});
  }
  return s;
}

// CPU time of the calling thread, ms: unlike wall time it does not grow when a loaded
// machine preempts the benchmark.
double thread_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return 1e3 * double(now.tv_sec) + 1e-6 * double(now.tv_nsec);
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t index = std::min(values.size() - 1,
                                     static_cast<std::size_t>(fraction * double(values.size() - 1) + 0.5));
  return values[index];
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 50, boxes = 12;
  bool verbose = false;
  std::vector<std::string> overrides;
  unsigned seed = 1;
  std::string config = std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--scenes") scenes = std::atoi(argv[i + 1]);
    else if (flag == "--boxes") boxes = std::atoi(argv[i + 1]);
    else if (flag == "--seed") seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (flag == "--config") config = argv[i + 1];
    else if (flag == "--set") overrides.push_back(argv[i + 1]);
    else if (flag == "--verbose") verbose = std::string(argv[i + 1]) == "1";
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  const PlannerParams params = PlannerParams::from_file(config, overrides);
  std::vector<double> total, planning, map, cpu;
  int successes = 0;
  long iterations = 0;
  for (int k = 0; k < scenes; ++k) {
    const scenario::World world(random_boxes(seed + static_cast<unsigned>(k), boxes));
    Planner planner(world, autotrans::vehicle::default_vehicle(), params);
    const double cpu_start = thread_cpu_ms();
    const PlanOutcome outcome = planner.plan();
    cpu.push_back(thread_cpu_ms() - cpu_start);
    const auto stat = [&](const char* key) {
      const auto it = outcome.file.stats.find(key);
      return it == outcome.file.stats.end() ? 0.0 : it->second;
    };
    total.push_back(stat("time_ms.total"));
    planning.push_back(stat("time_ms.frontend") + stat("time_ms.backend"));
    map.push_back(stat("time_ms.map"));
    iterations += static_cast<long>(stat("iterations"));
    if (verbose) {
      std::printf("scene %d: %s total %.2f ms front %.2f back %.2f check %.2f it %.0f ev %.0f exp %.0f "
                  "pieces %.0f retries %.0f\n",
                  k, outcome.file.status.c_str(), stat("time_ms.total"), stat("time_ms.frontend"),
                  stat("time_ms.backend"), stat("time_ms.check"), stat("iterations"),
                  stat("evaluations"), stat("expansions"), stat("pieces"), stat("retries"));
    }
    if (outcome.exit_code == 0) {
      ++successes;
    } else {
      std::printf("scene %d (seed %u) failed: %s\n", k, seed + static_cast<unsigned>(k),
                  outcome.file.reason.c_str());
    }
  }
  std::printf("planner_bench: %d scenes, %d boxes, seeds %u..%u\n", scenes, boxes, seed,
              seed + static_cast<unsigned>(scenes) - 1);
  std::printf("  success rate            %.1f %% (%d / %d)\n", 100.0 * successes / scenes,
              successes, scenes);
  std::printf("  time_ms.total           median %.2f  p95 %.2f  (front end + back end + checks)\n",
              percentile(total, 0.5), percentile(total, 0.95));
  std::printf("  plan() thread CPU time  median %.2f  p95 %.2f  (same work, without preemption)\n",
              percentile(cpu, 0.5), percentile(cpu, 0.95));
  std::printf("  front end + back end    median %.2f  p95 %.2f\n", percentile(planning, 0.5),
              percentile(planning, 0.95));
  std::printf("  time_ms.map (ESDF)      median %.2f  p95 %.2f  (not plan time)\n",
              percentile(map, 0.5), percentile(map, 0.95));
  std::printf("  L-BFGS iterations       mean %.1f\n", double(iterations) / scenes);
  return 0;
}
