// `autotrans check`: the independent validity check of a trajectory file against a
// scenario (../shared/specs/scenario-v1.md, "What makes a trajectory valid").
//   autotrans check --scenario FILE.yaml --trajectory traj.json [--vehicle-config FILE]
//                   [--set vehicle.KEY=VALUE ...] [--png out.png]
// The vehicle: --vehicle-config, else the scenario's `vehicle:` file, else
// config/vehicle.yaml. A trajectory that records another vehicle (other cable length,
// masses, radii or limits) is refused: not valid for this one.
// Exit: 0 valid, 1 not valid (each failure printed), 2 bad input.
#include <cstdio>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/planner/trajectory_plot.hpp"
#include "autotrans/runtime/params.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "planner_io.hpp"

namespace autotrans::cli {

int check_command(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::puts("usage: autotrans check --scenario FILE.yaml --trajectory traj.json [--vehicle-config FILE]\n"
              "                       [--set vehicle.KEY=VALUE ...] [--png out.png]");
    return 0;
  }
  const std::string scenario_path = take_option(args, "--scenario");
  const std::string trajectory_path = take_option(args, "--trajectory");
  const std::string png = take_option(args, "--png");
  const std::string vehicle_config = take_option(args, "--vehicle-config");
  std::vector<std::string> sets = take_all(args, "--set");
  const std::vector<std::string> vehicle_sets = take_vehicle_sets(sets);
  if (!sets.empty()) throw runtime::ConfigError("", 0, "--set", "check takes only vehicle.KEY=VALUE, got '" + sets[0] + "'");
  reject_leftovers(args, "check");
  if (scenario_path.empty()) throw runtime::ConfigError("", 0, "--scenario", "required");
  if (trajectory_path.empty()) throw runtime::ConfigError("", 0, "--trajectory", "required");

  const scenario::World world = load_world(scenario_path);
  const planner::TrajectoryFile file = load_trajectory(trajectory_path);
  const std::string vehicle_path = vehicle_file_for(world.scenario(), vehicle_config);
  const vehicle::Vehicle vehicle = load_vehicle_for(world.scenario(), vehicle_config, vehicle_sets);
  if (file.vehicle.empty()) {
    std::printf("%s: records no vehicle (written before trajectories did); checking against %s\n",
                trajectory_path.c_str(), vehicle_path.c_str());
  } else if (const auto mismatches = vehicle::planning_mismatches(file.vehicle, vehicle); !mismatches.empty()) {
    std::printf("check: NOT valid: %s was planned for another vehicle than %s\n", trajectory_path.c_str(),
                vehicle_path.c_str());
    for (const std::string& line : mismatches) std::printf("  FAIL vehicle %s\n", line.c_str());
    return 1;
  }
  if (file.status != "ok") {
    std::printf("%s: status %s (%s): nothing to check\n", trajectory_path.c_str(), file.status.c_str(),
                file.reason.c_str());
    return 1;
  }
  const planner::CheckLimits limits = planner::CheckLimits::for_vehicle(vehicle, world.scenario());
  const planner::CheckReport report = planner::check_trajectory(world, file.trajectory, limits);
  print_check_report(report, stdout);
  if (!png.empty()) {
    planner::PlotOptions plot(vehicle);
    plot.v_max = limits.v_max;
    planner::plot_trajectory(world, file.trajectory, png, plot);
  }
  return report.valid ? 0 : 1;
}

}  // namespace autotrans::cli
