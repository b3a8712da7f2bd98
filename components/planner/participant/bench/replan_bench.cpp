// replan_bench: replanning along flown trajectories. For the first N scenes of each
// benchmark family the planner plans start to goal; then, every `step` seconds along that
// trajectory, plan_from_state replans from its state to the same goal twice: with the
// search's seed only, and with the flown trajectory as the continuation (what the
// participant does after a drift). Prints, per family, how many replans pass the checks
// and their median and 95th percentile wall time.
//
//   replan_bench [--scenes N] [--seed S] [--step SECONDS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "autotrans/planner/replan.hpp"
#include "autotrans/planner/scenario_families.hpp"

namespace {

using namespace autotrans::planner;

int usage() {
  std::fprintf(stderr, "usage: replan_bench [--scenes N] [--seed S] [--step SECONDS]\n");
  return 2;
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(fraction * values.size()))];
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 6;
  unsigned long seed = 1;
  double step = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return usage();
    const char* value = argv[++i];
    if (arg == "--scenes") scenes = std::atoi(value);
    else if (arg == "--seed") seed = std::strtoul(value, nullptr, 10);
    else if (arg == "--step") step = std::atof(value);
    else return usage();
  }
  if (scenes < 1 || !(step > 0.0)) return usage();
  const PlannerParams params = PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", {});
  std::printf("%-8s %8s | %-26s | %-26s\n", "family", "replans", "search seed: ok, median, p95", "continuation: ok, median, p95");
  for (const ScenarioFamily family : {ScenarioFamily::kSquares, ScenarioFamily::kGap, ScenarioFamily::kClutter}) {
    int valid[2] = {0, 0};
    std::vector<double> milliseconds[2];
    for (int index = 0; index < scenes; ++index) {
      const autotrans::scenario::Scenario problem = generate_scenario(family, seed, index);
      const autotrans::scenario::World world(problem);
      const PlanOutcome flown = Planner(world, autotrans::vehicle::default_vehicle(), params).plan();
      if (flown.exit_code != 0) continue;
      const Esdf esdf(world, problem.bounds.min, problem.bounds.max, params.esdf);
      const PayloadTrajectory& trajectory = flown.file.trajectory;
      for (double t = step; t < trajectory.duration() - step; t += step) {
        for (int with_continuation = 0; with_continuation < 2; ++with_continuation) {
          ReplanRequest request;
          request.head = state_at(trajectory, t);
          request.goal = problem.goal.payload;
          if (with_continuation == 1) {
            request.continuation = &trajectory;
            request.continuation_time = t;
          }
          const auto start = std::chrono::steady_clock::now();
          const ReplanResult result = plan_from_state(request, world, esdf, autotrans::vehicle::default_vehicle(), params);
          milliseconds[with_continuation].push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
          valid[with_continuation] += result.ok() ? 1 : 0;
        }
      }
    }
    const std::size_t count = milliseconds[0].size();
    std::printf("%-8s %8zu | %4d %8.1f ms %8.1f ms | %4d %8.1f ms %8.1f ms\n", family_name(family), count, valid[0],
                percentile(milliseconds[0], 0.5), percentile(milliseconds[0], 0.95), valid[1],
                percentile(milliseconds[1], 0.5), percentile(milliseconds[1], 0.95));
  }
  return 0;
}
