#include "mission_file.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "autotrans/scenario/world.hpp"
#include "autotrans/sim/simulator.hpp"
#include "yaml_reader.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

namespace {

Eigen::Vector3d point(const YamlReader& reader, const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence() || node.size() != 3) reader.fail(node, field, "expected [x, y, z] in metres");
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = reader.number(node[i], field, -1e6, 1e6);
  return p;
}

std::string describe(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

// A goal the flight cannot end at: outside the bounds, or a payload sphere that meets a solid.
void check_goal(const YamlReader& reader, const YAML::Node& at, const std::string& field, const MissionGoal& goal,
                const scenario::World& world, const vehicle::Vehicle& vehicle) {
  const scenario::Bounds& bounds = world.scenario().bounds;
  const double r = vehicle.payload_radius;
  for (int i = 0; i < 3; ++i)
    if (goal.payload[i] - r < bounds.min[i] || goal.payload[i] + r > bounds.max[i])
      reader.fail(at, field,
                  "the payload at " + describe(goal.payload) + " (radius " + std::to_string(r) +
                      " m) is outside the scenario's bounds " + describe(bounds.min) + " .. " + describe(bounds.max));
  if (const auto contact = world.sphere_contact(goal.payload, r))
    reader.fail(at, field,
                "the payload at " + describe(goal.payload) + " is inside " + contact->obstacle + " (" +
                    std::to_string(contact->depth) + " m deep); choose a goal in free space");
}

}  // namespace

Mission read_mission_file(const std::string& path, const std::string& config_dir) {
  const YAML::Node root = load_yaml_file(path, "mission file");
  if (!root.IsMap()) throw ConfigError(path, root.Mark().line + 1, "", "expected a mapping");
  const YamlReader top(path, "");
  top.only_keys(root, {"format", "name", "scenario", "vehicle", "map", "clock", "time_limit_s", "seed",
                       "respawn", "security", "disturbances", "arrival", "goals"});
  auto required = [&](const char* key, const char* what) {
    if (!root[key]) throw ConfigError(path, 1, key, std::string("required: ") + what);
    return root[key];
  };
  Mission mission;
  mission.path = path;
  if (top.text(required("format", kMissionFormat), "format") != kMissionFormat)
    top.fail(root["format"], "format", std::string("must be '") + kMissionFormat + "'");
  mission.name = top.text(required("name", "free text naming the mission"), "name");
  if (mission.name.empty()) top.fail(root["name"], "name", "must not be empty");
  const std::string base = directory_of(path);

  const YAML::Node scenario_node = required("scenario", "an autotrans-scenario/1 file, relative to this file");
  mission.scenario_path = relative_to(base, top.text(scenario_node, "scenario"));
  try {
    mission.scenario = scenario::load_scenario(mission.scenario_path);
  } catch (const scenario::ScenarioError& error) {
    top.fail(scenario_node, "scenario", std::string("cannot use '") + mission.scenario_path + "': " + error.what());
  }

  mission.vehicle_path = root["vehicle"] ? relative_to(base, top.text(root["vehicle"], "vehicle"))
                                         : config_dir + "/vehicle.yaml";
  try {
    mission.vehicle = vehicle::load_vehicle_file(mission.vehicle_path);
  } catch (const std::exception& error) {
    if (root["vehicle"]) top.fail(root["vehicle"], "vehicle", error.what());
    throw;
  }
  if (mission.scenario.vehicle) {
    try {
      vehicle::require_same_vehicle(*mission.scenario.vehicle, mission.vehicle, path);
    } catch (const std::exception& error) {
      top.fail(scenario_node, "scenario", error.what());
    }
  }

  const std::string map = top.text(required("map", "known or unknown"), "map");
  if (map != "known" && map != "unknown")
    top.fail(root["map"], "map", "'" + map + "' is not one of: known (the planner reads the scenario's solids), "
                                            "unknown (only what the mapper has seen)");
  mission.map = map == "known" ? MapKnowledge::Known : MapKnowledge::Unknown;
  if (root["clock"]) {
    const std::string clock = top.text(root["clock"], "clock");
    if (clock != "lockstep" && clock != "realtime")
      top.fail(root["clock"], "clock", "'" + clock + "' is not one of: lockstep, realtime");
    mission.lockstep = clock == "lockstep";
  }
  if (root["security"]) {
    mission.security = top.boolean(root["security"], "security");
    if (mission.security && mission.lockstep)
      top.fail(root["security"], "security",
               "needs clock: realtime (lockstep is not supported with DDS-Security: docs/security.md)");
  }
  if (root["respawn"]) {
    const std::string respawn = top.text(root["respawn"], "respawn");
    if (respawn != "never" && respawn != "on-failure")
      top.fail(root["respawn"], "respawn", "'" + respawn + "' is not one of: never, on-failure");
    mission.respawn = respawn == "on-failure";
    if (mission.respawn && mission.lockstep)
      top.fail(root["respawn"], "respawn",
               "on-failure needs clock: realtime (in lockstep a lost member ends the run: docs/lockstep.md)");
  }
  mission.time_limit_s = top.number(required("time_limit_s", "simulated seconds"), "time_limit_s", 1e-3, 86400);
  if (root["seed"]) mission.seed = static_cast<std::uint64_t>(top.number(root["seed"], "seed", 0, 4294967295.0));

  if (const YAML::Node disturbances = root["disturbances"]) {
    if (!disturbances.IsMap())
      top.fail(disturbances, "disturbances", "expected a mapping of simulator parameters (config/sim.yaml)");
    runtime::Params sim(sim::sim_schema());
    sim.load_file(config_dir + "/sim.yaml");
    for (const auto& item : disturbances) {
      const std::string key = top.key(item.first);
      const std::string value = top.text(item.second, "disturbances." + key);
      if (key == "seed") top.fail(item.first, "disturbances.seed", "set the mission's seed instead");
      sim.set_value(key, value, path, path, item.first.Mark().line + 1);  // names this file and line
      mission.disturbances.emplace_back(key, value);
    }
  }

  if (const YAML::Node arrival = root["arrival"]) {
    if (!arrival.IsMap()) top.fail(arrival, "arrival", "expected a mapping");
    const YamlReader reader(path, "arrival");
    reader.only_keys(arrival, {"position_tolerance", "speed_tolerance", "hold_s"});
    if (arrival["position_tolerance"])
      mission.arrival.position_tolerance = reader.number(arrival["position_tolerance"], "position_tolerance", 1e-3, 100);
    if (arrival["speed_tolerance"])
      mission.arrival.speed_tolerance = reader.number(arrival["speed_tolerance"], "speed_tolerance", 1e-3, 100);
    if (arrival["hold_s"]) mission.arrival.hold_s = reader.number(arrival["hold_s"], "hold_s", 0, 3600);
  }

  const YAML::Node goals = required("goals", "at least one goal");
  if (!goals.IsSequence() || goals.size() == 0) top.fail(goals, "goals", "expected a non-empty list of goals");
  const scenario::World world(mission.scenario);
  for (size_t k = 0; k < goals.size(); ++k) {
    const YAML::Node node = goals[k];
    const YamlReader reader(path, "goals[" + std::to_string(k) + "]");
    if (!node.IsMap()) reader.fail(node, "", "expected a mapping with payload: [x, y, z]");
    reader.only_keys(node, {"payload", "yaw", "hold_s"});
    MissionGoal goal;
    goal.line = node.Mark().line + 1;
    if (!node["payload"]) reader.fail(node, "payload", "required: [x, y, z] in metres");
    goal.payload = point(reader, node["payload"], "payload");
    if (node["yaw"]) goal.yaw = reader.number(node["yaw"], "yaw", -2 * M_PI, 2 * M_PI);
    if (node["hold_s"]) goal.hold_s = reader.number(node["hold_s"], "hold_s", 0, 3600);
    check_goal(reader, node["payload"], "payload", goal, world, mission.vehicle);
    mission.goals.push_back(goal);
  }
  return mission;
}

std::string mission_yaml(const Mission& mission) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "format: " << kMissionFormat << "\nname: " << mission.name << "\nscenario: " << mission.scenario_path
      << "\nvehicle: " << mission.vehicle_path << "\nmap: " << (mission.map == MapKnowledge::Known ? "known" : "unknown")
      << "\nclock: " << (mission.lockstep ? "lockstep" : "realtime") << "\ntime_limit_s: " << mission.time_limit_s
      << "\n";
  if (mission.respawn) out << "respawn: on-failure\n";
  if (mission.security) out << "security: true\n";
  if (mission.seed) out << "seed: " << *mission.seed << "\n";
  if (!mission.disturbances.empty()) {
    out << "disturbances:\n";
    for (const auto& [key, value] : mission.disturbances) out << "  " << key << ": " << value << "\n";
  }
  out << "arrival:\n  position_tolerance: " << mission.arrival.position_tolerance
      << "\n  speed_tolerance: " << mission.arrival.speed_tolerance << "\n  hold_s: " << mission.arrival.hold_s
      << "\ngoals:\n";
  for (const auto& goal : mission.goals)
    out << "  - payload: [" << goal.payload.x() << ", " << goal.payload.y() << ", " << goal.payload.z()
        << "]\n    yaw: " << goal.yaw << "\n    hold_s: " << goal.hold_s << "\n";
  return out.str();
}

}  // namespace autotrans::cli
