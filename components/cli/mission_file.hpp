// Mission files, format `autotrans-mission/1` (../shared/specs/mission-v1.md and the
// extensions in docs/missions.md): one flight — the scenario, the vehicle, what the
// planner knows of the world, the clock, disturbances, arrival tolerances and the goals
// in order. Reading is strict and checks everything that can be checked before launch:
// unknown keys, the scenario and vehicle files, the disturbance keys against the
// simulator's schema, and every goal against the scenario's bounds and solids. Every
// error is a ConfigError naming the file, the line and the key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "autotrans/scenario/scenario.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::cli {

inline constexpr const char* kMissionFormat = "autotrans-mission/1";

enum class MapKnowledge { Known, Unknown };

struct MissionGoal {
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();  // m, world
  double yaw = 0.0;                                   // rad
  double hold_s = 0.0;                                // wait at the goal before the next, s
  int line = 0;
};

// Arrival: the payload centre within position_tolerance of the goal and its speed below
// speed_tolerance, both held for hold_s without a break.
struct ArrivalTolerances {
  double position_tolerance = 0.15;  // m
  double speed_tolerance = 0.2;      // m/s
  double hold_s = 0.5;               // s
};

struct Mission {
  std::string path;           // the mission file
  std::string name;
  std::string scenario_path;  // absolute or relative to the working directory
  std::string vehicle_path;   // the vehicle file every participant flies
  MapKnowledge map = MapKnowledge::Known;
  bool lockstep = true;       // clock: lockstep (default) or realtime
  bool security = false;      // security: true: every participant secured (DDS-Security, docs/security.md)
  bool respawn = false;       // respawn: on-failure (real time only): the launcher restarts a flight participant that dies
  double time_limit_s = 0;    // simulated s
  std::optional<std::uint64_t> seed;
  std::vector<std::pair<std::string, std::string>> disturbances;  // simulator key, value (file order)
  ArrivalTolerances arrival;
  std::vector<MissionGoal> goals;
  scenario::Scenario scenario;
  vehicle::Vehicle vehicle;
};

// Reads and checks a mission file. `config_dir` holds the default vehicle.yaml and the
// simulator's sim.yaml that disturbances are checked against.
Mission read_mission_file(const std::string& path, const std::string& config_dir);

// The text a mission file of `mission` would hold (tools that generate missions).
std::string mission_yaml(const Mission& mission);

}  // namespace autotrans::cli
