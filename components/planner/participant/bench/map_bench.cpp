// map_bench: what a map update costs the planner participant without --scenario: the
// OctoMap rasterised and turned into an ESDF over the whole planning bounds (before
// session 6) against over map_region of a trip (the vehicle and the goal grown by
// map_margin, what the participant builds now). The map is the real geb079 building
// (../shared/data/geb079.bt, skipped with a message when absent), the trips are the six
// config/scenarios/geb079 start-goal pairs, the bounds are theirs. Then each trip is
// planned as the participant plans it (plan_from_state, the check world holding only the
// bounds) on the local field, and on the whole one when the local one has no path; and
// once more in scenario mode, with the exact geb079 world for the check (wall time).
//
//   map_bench [--repeats N] [--margin M]
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/replan.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"

namespace {

using namespace autotrans;

// Plans the trip on `grid`'s ESDF as the participant does; "ok 12.3 ms" or the reason.
std::string plan_on(const planner::OccupancyGrid& grid, const scenario::Scenario& trip,
                    const planner::PlannerParams& params) {
  scenario::Scenario bounds_only;
  bounds_only.name = trip.name;
  bounds_only.bounds = trip.bounds;
  bounds_only.start = trip.start;
  bounds_only.goal = trip.goal;
  const scenario::World world(bounds_only);
  const planner::Esdf esdf(grid, params.esdf);
  planner::ReplanRequest request;
  request.head.col(0) = trip.start.payload;
  request.goal = trip.goal.payload;
  const planner::ReplanResult result = planner::plan_from_state(request, world, esdf, params);
  char line[160];
  if (result.ok()) {
    std::snprintf(line, sizeof line, "ok %.1f ms", result.file.stats.at("time_ms.total"));
  } else {
    std::snprintf(line, sizeof line, "failed: %.60s", result.file.reason.c_str());
  }
  return line;
}

// Median wall time (ms) of rasterising `map` over `region` and building its ESDF.
double build_ms(const planner::OctomapMap& map, const scenario::Bounds& region, int repeats, long& voxels) {
  std::vector<double> times;
  planner::OccupancyGrid grid;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    map.rasterize(region.min, region.max, 0.1, grid);
    const planner::Esdf esdf(grid, planner::EsdfParams{});
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    voxels = static_cast<long>(grid.size.prod());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  double margin = 3.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--repeats") repeats = std::atoi(argv[i + 1]);
    else if (arg == "--margin") margin = std::atof(argv[i + 1]);
    else repeats = 0;
  }
  if (repeats < 1 || !(margin > 0.0)) {
    std::fprintf(stderr, "usage: map_bench [--repeats N] [--margin M]\n");
    return 2;
  }
  const std::string data = AUTOTRANS_SOURCE_DIR "/../shared/data/geb079.bt";
  if (!std::filesystem::exists(data)) {
    std::printf("map_bench: %s is absent; skipped\n", data.c_str());
    return 0;
  }
  try {
    octomap::OcTree tree(data);
    planner::OctomapMap map;
    if (auto error = map.apply(planner::octomap_blob(tree), true, 1, 0)) {
      std::fprintf(stderr, "map_bench: %s\n", error->c_str());
      return 1;
    }
    const planner::PlannerParams params =
        planner::PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", {});
    std::printf("%-14s %22s %22s %8s  %s\n", "trip", "whole bounds ms (vox)", "local region ms (vox)", "ratio",
                "plan on the local field (else on the whole one)");
    const std::string dir = AUTOTRANS_SOURCE_DIR "/config/scenarios/geb079";
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& file : files) {
      const scenario::Scenario trip = scenario::load_scenario(file);
      const scenario::Bounds region =
          planner::map_region({trip.start.payload, trip.goal.payload}, margin, trip.bounds);
      long whole_voxels = 0, local_voxels = 0;
      const double whole = build_ms(map, trip.bounds, repeats, whole_voxels);
      const double local = build_ms(map, region, repeats, local_voxels);
      planner::OccupancyGrid grid;
      map.rasterize(region.min, region.max, params.esdf.resolution, grid);
      std::string plan = plan_on(grid, trip, params);
      if (plan.rfind("failed: no path", 0) == 0) {
        map.rasterize(trip.bounds.min, trip.bounds.max, params.esdf.resolution, grid);
        plan = "local: no path; whole: " + plan_on(grid, trip, params);
      }
      // Scenario mode (the exact octomap world for the check) on the local field.
      {
        const scenario::World exact(trip);
        const planner::Esdf esdf(grid, params.esdf);
        planner::ReplanRequest request;
        request.head.col(0) = trip.start.payload;
        request.goal = trip.goal.payload;
        const auto start = std::chrono::steady_clock::now();
        const planner::ReplanResult result = planner::plan_from_state(request, exact, esdf, params);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        char line[96];
        std::snprintf(line, sizeof line, "; exact-world check: %s, %.1f ms wall", result.ok() ? "ok" : "failed", ms);
        plan += line;
      }
      std::printf("%-14s %10.1f (%9ld) %10.1f (%9ld) %7.1fx  %s\n", std::filesystem::path(file).stem().c_str(), whole,
                  whole_voxels, local, local_voxels, whole / local, plan.c_str());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
