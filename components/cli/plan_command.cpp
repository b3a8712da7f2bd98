// `autotrans plan`: plans the payload trajectory of a scenario file and writes it
// as autotrans-trajectory/1.
//   autotrans plan --scenario FILE.yaml --out traj.json [--backend lbfgs|ipopt]
//                  [--set key=value ...] [--planner-config FILE] [--vehicle-config FILE]
//                  [--png out.png]
// --set takes any key of config/planner.yaml, or vehicle.KEY for the vehicle file. The
// vehicle: --vehicle-config, else the scenario's `vehicle:` file, else config/vehicle.yaml;
// the trajectory file records it. Exit: 0 status ok, 3 status failed (the reason says
// why; the file is written either way), 2 bad input.
#include <cstdio>

#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/trajectory_plot.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/params.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "planner_io.hpp"

namespace autotrans::cli {

namespace {

constexpr const char* kUsage =
    "usage: autotrans plan --scenario FILE.yaml --out traj.json [--backend lbfgs|ipopt]\n"
    "                      [--set key=value ...] [--planner-config FILE] [--vehicle-config FILE]\n"
    "                      [--png out.png]\n"
    "  --set vehicle.KEY=VALUE overrides a key of the vehicle file\n";

}  // namespace

int plan_command(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::string scenario_path = take_option(args, "--scenario");
  const std::string out = take_option(args, "--out");
  const std::string png = take_option(args, "--png");
  std::string backend_name = take_option(args, "--backend");
  std::string config = take_option(args, "--planner-config");
  const std::string vehicle_config = take_option(args, "--vehicle-config");
  std::vector<std::string> sets = take_all(args, "--set");
  const std::vector<std::string> vehicle_sets = take_vehicle_sets(sets);
  reject_leftovers(args, "plan");
  if (scenario_path.empty()) throw runtime::ConfigError("", 0, "--scenario", "required");
  if (out.empty()) throw runtime::ConfigError("", 0, "--out", "required");
  if (backend_name.empty()) backend_name = "lbfgs";
  planner::Backend backend = planner::Backend::kLbfgs;
  if (backend_name == "ipopt") {
    backend = planner::Backend::kIpopt;
  } else if (backend_name != "lbfgs") {
    throw runtime::ConfigError("", 0, "--backend", "expected lbfgs or ipopt, got '" + backend_name + "'");
  }
  if (config.empty()) config = runtime::config_dir() + "/planner.yaml";

  // Everything is read and checked before planning starts.
  const planner::PlannerParams params = planner::PlannerParams::from_file(config, sets);
  const scenario::World world = load_world(scenario_path);
  const vehicle::Vehicle vehicle = load_vehicle_for(world.scenario(), vehicle_config, vehicle_sets);
  planner::Planner planner(world, vehicle, params);
  planner::PlanOutcome outcome = planner.plan(backend);
  planner::write_trajectory_file(out, outcome.file);

  const auto stat = [&](const char* key) {
    const auto it = outcome.file.stats.find(key);
    return it == outcome.file.stats.end() ? 0.0 : it->second;
  };
  std::printf("plan %s: %s%s%s  (%s, %.1f ms: front end %.1f, back end %.1f; map %.1f ms)\n",
              world.scenario().name.c_str(), outcome.file.status.c_str(), outcome.file.reason.empty() ? "" : ": ",
              outcome.file.reason.c_str(), outcome.file.backend.c_str(), stat("time_ms.total"),
              stat("time_ms.frontend"), stat("time_ms.backend"), stat("time_ms.map"));
  if (!outcome.file.trajectory.empty()) print_check_report(outcome.check, stdout);
  if (!png.empty()) {
    planner::PlotOptions plot(vehicle);
    plot.v_max = world.scenario().limits.v_max_or(vehicle.v_max);
    planner::plot_trajectory(world, outcome.file.trajectory, png, plot);
  }
  return outcome.exit_code;
}

}  // namespace autotrans::cli
