// Loading scenarios and trajectories for the planner commands, with bad input
// turned into runtime::ConfigError (file, line, key: exit code 2), and the printed
// form of a check report.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/scenario/world.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::cli {

scenario::World load_world(const std::string& scenario_path);

// Which vehicle file a tool uses for a scenario: `explicit_file` (--vehicle-config) when
// given, else the file the scenario names (`vehicle:`), else config/vehicle.yaml.
std::string vehicle_file_for(const scenario::Scenario& scenario, const std::string& explicit_file);

// Splits `vehicle.KEY=VALUE` assignments off `sets` (they override the vehicle file;
// the rest stay for the tool's own parameter file), returned without the prefix.
std::vector<std::string> take_vehicle_sets(std::vector<std::string>& sets);

// That vehicle file with the overrides; runtime::ConfigError on bad input.
vehicle::Vehicle load_vehicle_for(const scenario::Scenario& scenario, const std::string& explicit_file,
                                  const std::vector<std::string>& vehicle_sets);
planner::TrajectoryFile load_trajectory(const std::string& path);
void print_check_report(const planner::CheckReport& report, std::FILE* out);

}  // namespace autotrans::cli
