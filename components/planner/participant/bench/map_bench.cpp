// map_bench: what a map update costs the planner participant without --scenario, and how
// its plans go. The map is the real geb079 building (../shared/data/geb079.bt, skipped
// with a message when absent); the trips are the six config/scenarios/geb079 start-goal
// pairs, the planning bounds are theirs. Per trip:
//  - whole: the OctoMap rasterised and turned into an ESDF over the whole bounds (what
//    every map update cost before the local box, commit b2ee542);
//  - local: MapField::cover for the start and goal (map_margin): the ESDF of the local
//    box, what the participant builds now;
//  - the plan as the participant makes it (plan_from_state on the local field, its world
//    only the bounds; on the whole bounds when the box has no path), then checked against
//    the exact leaves of the map, which the participant does not have;
//  - the plan in scenario mode: plan_from_state with the exact world for its check, on the
//    same field (wall time).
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
#include "autotrans/planner/map_field.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/participant_params.hpp"
#include "autotrans/planner/replan.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"

namespace {

using namespace autotrans;
using Clock = std::chrono::steady_clock;
// The default vehicle (config/vehicle.yaml holds the same).
const vehicle::Vehicle kVehicle = vehicle::default_vehicle();

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Plans the trip as the participant does in map mode (its world holds only the bounds,
// collisions come from the field) and checks the result against the exact leaves of the
// map (the trip's octomap scenario): "ok 12.3 ms, exact check valid (clearance 0.081 m)".
std::string plan_on(const planner::MapField& field, const scenario::Scenario& trip, const scenario::World& exact,
                    const planner::PlannerParams& params, double map_clearance, bool& no_path) {
  scenario::Scenario bounds_only;
  bounds_only.name = trip.name;
  bounds_only.bounds = trip.bounds;
  bounds_only.start = trip.start;
  bounds_only.goal = trip.goal;
  const scenario::World world(bounds_only);
  planner::ReplanRequest request;
  request.head.col(0) = trip.start.payload;
  request.goal = trip.goal.payload;
  request.min_field_clearance = map_clearance;  // as the participant's map mode
  const planner::ReplanResult result = planner::plan_from_state(request, world, field.esdf(), kVehicle, params);
  no_path = !result.ok() && result.file.reason.rfind("no path", 0) == 0;
  char line[200];
  if (!result.ok()) {
    std::snprintf(line, sizeof line, "failed: %.60s", result.file.reason.c_str());
    return line;
  }
  planner::CheckLimits limits = planner::CheckLimits::for_vehicle(kVehicle, trip);
  limits.sample_step = params.check_sample_step;
  const planner::CheckReport report = planner::check_trajectory(exact, result.file.trajectory, limits);
  const double clearance =
      std::min({report.min_clearance_payload, report.min_clearance_cable, report.min_clearance_quadrotor});
  std::snprintf(line, sizeof line, "ok %.1f ms, exact check %s (clearance %.3f m)",
                result.file.stats.at("time_ms.total"), report.valid ? "valid" : "INVALID", clearance);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  // The participant's own parameters (map_margin, map_clearance): one source of truth.
  planner::ParticipantParams participant;
  try {
    participant = planner::ParticipantParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner_participant.yaml", {});
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map_bench: %s\n", error.what());
    return 2;
  }
  int repeats = 5;
  double margin = participant.map_margin;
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
  // The most work one incremental update may cause: the 61-byte update whose root is one
  // leaf, against a region of exactly MapUpdateLimits::max_changed_voxels (2^21) voxels.
  {
    const std::string header = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.1\ndata\n";
    std::vector<std::uint8_t> root_leaf(header.begin(), header.end());
    root_leaf.insert(root_leaf.end(), {0, 0});
    planner::MapUpdateLimits limits;
    limits.region = {Eigen::Vector3d::Zero(), Eigen::Vector3d(12.8, 12.8, 12.8)};  // 128^3 voxels of 0.1 m
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
      octomap::OcTree base(0.1);
      base.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
      planner::OctomapMap map(limits);
      if (map.apply(planner::octomap_blob(base), true, 1, 0, 0.1)) return 1;
      const auto start = Clock::now();
      if (auto error = map.apply(root_leaf, false, 2, 1, 0.1)) {
        std::fprintf(stderr, "map_bench: %s\n", error->c_str());
        return 1;
      }
      ms.push_back(ms_since(start));
    }
    std::printf("worst incremental update (2^21 voxels, the limit): median %.0f ms over %d\n", median(ms), repeats);
  }
  const std::string data = AUTOTRANS_SOURCE_DIR "/../shared/data/geb079.bt";
  if (!std::filesystem::exists(data)) {
    std::printf("map_bench: %s is absent; skipped\n", data.c_str());
    return 0;
  }
  try {
    octomap::OcTree tree(data);
    planner::OctomapMap map;
    if (auto error = map.apply(planner::octomap_blob(tree), true, 1, 0, tree.getResolution())) {
      std::fprintf(stderr, "map_bench: %s\n", error->c_str());
      return 1;
    }
    const planner::PlannerParams params =
        planner::PlannerParams::from_file(AUTOTRANS_SOURCE_DIR "/config/planner.yaml", {});
    std::printf("%-14s %16s %16s %7s  %s\n", "trip", "whole ESDF ms", "local field ms", "ratio",
                "participant's plan (local field, else whole bounds)");
    const std::string dir = AUTOTRANS_SOURCE_DIR "/config/scenarios/geb079";
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& file : files) {
      const scenario::Scenario trip = scenario::load_scenario(file);
      std::vector<double> whole, local;
      planner::OccupancyGrid grid;
      planner::MapField field(trip.bounds, margin, kVehicle.cable_length + kVehicle.quad_radius, params.esdf);
      for (int r = 0; r < repeats; ++r) {
        Clock::time_point start = Clock::now();
        map.rasterize(trip.bounds.min, trip.bounds.max, params.esdf.resolution, grid);
        const planner::Esdf esdf(grid, params.esdf);
        whole.push_back(ms_since(start));
        field.map_changed();
        start = Clock::now();
        field.cover(map, {trip.start.payload, trip.goal.payload});
        local.push_back(ms_since(start));
      }
      const scenario::World exact(trip);
      bool no_path = false;
      std::string plan = plan_on(field, trip, exact, params, participant.map_clearance, no_path);
      if (no_path) {
        field.cover_whole(map);
        plan = "box: no path; whole bounds (" + std::to_string(field.build_ms()).substr(0, 5) +
               " ms to build): " + plan_on(field, trip, exact, params, participant.map_clearance, no_path);
      }
      {  // Scenario mode: the exact world is the check's (wall time of plan_from_state).
        planner::ReplanRequest request;
        request.head.col(0) = trip.start.payload;
        request.goal = trip.goal.payload;
        const Clock::time_point start = Clock::now();
        const planner::ReplanResult result = planner::plan_from_state(request, exact, field.esdf(), kVehicle, params);
        char line[96];
        std::snprintf(line, sizeof line, "; scenario mode %s %.1f ms wall", result.ok() ? "ok" : "failed", ms_since(start));
        plan += line;
      }
      std::printf("%-14s %16.1f %16.1f %6.1fx  %s\n", std::filesystem::path(file).stem().c_str(), median(whole),
                  median(local), median(whole) / median(local), plan.c_str());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
