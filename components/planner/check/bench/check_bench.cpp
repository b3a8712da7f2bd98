// check_bench: the wall time of the independent trajectory check (check_trajectory)
// on planned trajectories, for example a `bench planning --out DIR` folder: every
// NAME.json with status ok next to its NAME.yaml scenario is checked `--repeats` times,
// at the planner's sample step (2 ms). Prints per file the median time and the queries,
// then the median over files.
//
//   check_bench --dir DIR [--repeats N] [--step S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace autotrans;
  std::string dir;
  int repeats = 20;
  double step = 0.002;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--dir") dir = argv[i + 1];
    else if (arg == "--repeats") repeats = std::atoi(argv[i + 1]);
    else if (arg == "--step") step = std::atof(argv[i + 1]);
    else dir.clear();
  }
  if (dir.empty() || repeats < 1 || !(step > 0.0)) {
    std::fprintf(stderr, "usage: check_bench --dir DIR [--repeats N] [--step S]\n");
    return 2;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<double> medians;
  try {
    for (const auto& json : files) {
      std::filesystem::path yaml = json;
      yaml.replace_extension(".yaml");
      if (!std::filesystem::exists(yaml)) continue;
      const planner::TrajectoryFile file = planner::read_trajectory_file(json.string());
      if (file.status != "ok") continue;
      const scenario::World world(scenario::load_scenario(yaml.string()));
      planner::CheckLimits limits = planner::CheckLimits::for_vehicle(autotrans::vehicle::default_vehicle(), world.scenario());
      limits.sample_step = step;
      std::vector<double> times;
      planner::CheckReport report;
      for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        report = planner::check_trajectory(world, file.trajectory, limits);
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      }
      medians.push_back(median(times));
      std::printf("%-14s %s %6d samples %5d queries %7.3f ms | clearance %.6f %.6f %.6f thrust %.6f %.6f tilt %.6f "
                  "speed %.6f acc %.6f az %.6f\n",
                  json.stem().c_str(), report.valid ? "valid  " : "invalid", report.samples, report.clearance_queries,
                  medians.back(), report.min_clearance_payload, report.min_clearance_cable,
                  report.min_clearance_quadrotor, report.min_thrust, report.max_thrust, report.max_tilt_deg,
                  report.max_speed, report.max_acceleration, report.min_vertical_acceleration);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "check_bench: %s\n", error.what());
    return 2;
  }
  std::printf("%zu trajectories, median check time %.3f ms\n", medians.size(), median(medians));
  return medians.empty() ? 1 : 0;
}
