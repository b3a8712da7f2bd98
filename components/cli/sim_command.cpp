// `autotrans sim`: the simulator headless, with no other participant, for tests
// and for checking the physics from outside.
//   autotrans sim --scenario FILE --duration T --rotors hover|RPM|FILE.csv
//                 [--set key=value ...] [--log out.csv]
//                 [--vehicle-config FILE] [--sim-config FILE]
// --set takes any key of config/sim.yaml, or vehicle.KEY for config/vehicle.yaml.
// Exit: 0 the run completed, 3 it ended in a crash (reported with time, body and
// place), 2 bad input.
#include <cmath>
#include <cstdio>

#include "autotrans/scenario/scenario.hpp"
#include "autotrans/sim/crash.hpp"
#include "autotrans/sim/rotor_schedule.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/sim/truth_log.hpp"
#include "autotrans/runtime/node.hpp"
#include "commands.hpp"
#include "planner_io.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

int sim_command(std::vector<std::string> args) {
  std::string scenario_path, rotors = "hover", log_path;
  std::string vehicle_config;  // --vehicle-config, else the scenario's vehicle file, else config/vehicle.yaml
  std::string sim_config = runtime::config_dir() + "/sim.yaml";
  double duration = -1;
  std::vector<std::string> sets;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (i + 1 >= args.size()) throw ConfigError("", 0, flag, "unexpected or missing a value");
    const std::string value = args[++i];
    if (flag == "--scenario") {
      scenario_path = value;
    } else if (flag == "--duration") {
      char* end = nullptr;
      duration = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !std::isfinite(duration) || duration <= 0)
        throw ConfigError("", 0, "--duration", "expected a positive number of seconds, got '" + value + "'");
    } else if (flag == "--rotors") {
      rotors = value;
    } else if (flag == "--set") {
      sets.push_back(value);
    } else if (flag == "--log") {
      log_path = value;
    } else if (flag == "--vehicle-config") {
      vehicle_config = value;
    } else if (flag == "--sim-config") {
      sim_config = value;
    } else {
      throw ConfigError("", 0, flag, "unknown option (see autotrans sim in `autotrans --help`)");
    }
  }
  if (scenario_path.empty()) throw ConfigError("", 0, "--scenario", "required");
  if (duration <= 0) throw ConfigError("", 0, "--duration", "required");

  // Everything is read and checked before the first step.
  scenario::Scenario world_description;
  try {
    world_description = scenario::load_scenario(scenario_path);
  } catch (const scenario::ScenarioError& error) {
    throw ConfigError(error.file(), error.line(), error.key(), error.what());
  }
  runtime::Params vehicle_params(vehicle::vehicle_schema()), sim_params(sim::sim_schema());
  vehicle_params.load_file(vehicle_file_for(world_description, vehicle_config));
  sim_params.load_file(sim_config);
  for (const auto& assignment : sets) {
    if (assignment.rfind("vehicle.", 0) == 0) {
      vehicle_params.set_from_string(assignment.substr(8), "--set");
    } else {
      sim_params.set_from_string(assignment, "--set");
    }
  }
  const vehicle::Vehicle vehicle = vehicle::vehicle_from(vehicle_params);
  const sim::RotorSchedule schedule = sim::RotorSchedule::parse(rotors);
  sim::Simulator simulator(vehicle, sim::sim_from(sim_params));
  const sim::CrashDetector crashes(world_description, simulator.true_vehicle());
  simulator.reset(world_description.start.payload, world_description.start.yaw);

  std::unique_ptr<sim::TruthLog> log;
  if (!log_path.empty()) {
    const std::string header = "autotrans sim --scenario " + scenario_path + " --rotors " + rotors + "\n" +
                               "[vehicle]\n" + vehicle_params.describe() + "[sim]\n" + sim_params.describe();
    log = std::make_unique<sim::TruthLog>(log_path, header);
  }
  const Eigen::Vector4d hover = simulator.physics().hover_rotor_speeds();
  const auto steps = static_cast<uint64_t>(std::llround(duration / simulator.params().step));
  std::optional<sim::Crash> crash;
  double tension = simulator.physics().tension();
  if (log) log->write(0.0, simulator.physics().state(), tension);
  for (uint64_t k = 0; k < steps; ++k) {
    simulator.set_rotor_command(schedule.command(simulator.time(), hover));
    const sim::StepOutput out = simulator.step();
    tension = out.physics.tension;
    if (log) log->write(simulator.time(), simulator.physics().state(), tension);
    crash = crashes.check(simulator.physics());
    if (crash) break;
  }
  if (log && !log->close()) throw std::runtime_error("writing the log '" + log_path + "' failed");
  const auto& s = simulator.physics().state();
  if (crash) {
    std::printf("crash at t = %.3f s: %s touched %s at (%.3f, %.3f, %.3f)\n", simulator.time(), crash->body.c_str(),
                crash->obstacle.c_str(), crash->point.x(), crash->point.y(), crash->point.z());
    return 3;
  }
  std::printf("ran %.3f s (%llu steps): payload at (%.4f, %.4f, %.4f), quadrotor at (%.4f, %.4f, %.4f), cable %s\n",
              simulator.time(), static_cast<unsigned long long>(simulator.steps()), s.payload_position.x(),
              s.payload_position.y(), s.payload_position.z(), s.quad_position.x(), s.quad_position.y(),
              s.quad_position.z(), s.cable_taut ? "taut" : "slack");
  return 0;
}

}  // namespace autotrans::cli
