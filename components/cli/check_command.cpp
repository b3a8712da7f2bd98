// `autotrans check`: the independent validity check of a trajectory file against a
// scenario (../shared/specs/scenario-v1.md, "What makes a trajectory valid").
//   autotrans check --scenario FILE.yaml --trajectory traj.json [--png out.png]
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
    std::puts("usage: autotrans check --scenario FILE.yaml --trajectory traj.json [--png out.png]");
    return 0;
  }
  const std::string scenario_path = take_option(args, "--scenario");
  const std::string trajectory_path = take_option(args, "--trajectory");
  const std::string png = take_option(args, "--png");
  reject_leftovers(args, "check");
  if (scenario_path.empty()) throw runtime::ConfigError("", 0, "--scenario", "required");
  if (trajectory_path.empty()) throw runtime::ConfigError("", 0, "--trajectory", "required");

  const scenario::World world = load_world(scenario_path);
  const planner::TrajectoryFile file = load_trajectory(trajectory_path);
  if (file.status != "ok") {
    std::printf("%s: status %s (%s): nothing to check\n", trajectory_path.c_str(), file.status.c_str(),
                file.reason.c_str());
    return 1;
  }
  const planner::CheckLimits limits = planner::CheckLimits::for_scenario(world.scenario());
  const planner::CheckReport report = planner::check_trajectory(world, file.trajectory, limits);
  print_check_report(report, stdout);
  if (!png.empty()) {
    planner::PlotOptions plot;
    plot.v_max = limits.v_max;
    planner::plot_trajectory(world, file.trajectory, png, plot);
  }
  return report.valid ? 0 : 1;
}

}  // namespace autotrans::cli
