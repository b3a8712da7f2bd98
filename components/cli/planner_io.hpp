// Loading scenarios and trajectories for the planner commands, with bad input
// turned into runtime::ConfigError (file, line, key: exit code 2), and the printed
// form of a check report.
#pragma once

#include <cstdio>
#include <string>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/planner/trajectory_check.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::cli {

scenario::World load_world(const std::string& scenario_path);
planner::TrajectoryFile load_trajectory(const std::string& path);
void print_check_report(const planner::CheckReport& report, std::FILE* out);

}  // namespace autotrans::cli
