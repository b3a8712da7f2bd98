#include "planner_io.hpp"

#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {

std::string vehicle_file_for(const scenario::Scenario& scenario, const std::string& explicit_file) {
  if (!explicit_file.empty()) return explicit_file;
  if (scenario.vehicle) return *scenario.vehicle;
  return runtime::config_dir() + "/vehicle.yaml";
}

std::vector<std::string> take_vehicle_sets(std::vector<std::string>& sets) {
  std::vector<std::string> vehicle_sets, rest;
  for (const std::string& assignment : sets) {
    if (assignment.rfind("vehicle.", 0) == 0) {
      vehicle_sets.push_back(assignment.substr(8));
    } else {
      rest.push_back(assignment);
    }
  }
  sets = rest;
  return vehicle_sets;
}

vehicle::Vehicle load_vehicle_for(const scenario::Scenario& scenario, const std::string& explicit_file,
                                  const std::vector<std::string>& vehicle_sets) {
  return vehicle::load_vehicle_file(vehicle_file_for(scenario, explicit_file), vehicle_sets);
}

scenario::World load_world(const std::string& scenario_path) {
  try {
    return scenario::World(scenario::load_scenario(scenario_path));
  } catch (const scenario::ScenarioError& error) {
    throw runtime::ConfigError(error.file(), error.line(), error.key(), error.what());
  }
}

planner::TrajectoryFile load_trajectory(const std::string& path) {
  try {
    return planner::read_trajectory_file(path);
  } catch (const planner::TrajectoryError& error) {
    throw runtime::ConfigError(path, 0, error.field(), error.what());
  } catch (const std::invalid_argument& error) {
    throw runtime::ConfigError(path, 0, "pieces", error.what());
  }
}

void print_check_report(const planner::CheckReport& report, std::FILE* out) {
  std::fprintf(out, "check: %s (%d samples)\n", report.valid ? "valid" : "NOT valid", report.samples);
  std::fprintf(out, "  clearance, m:    payload %.3f  cable %.3f  quadrotor %.3f\n", report.min_clearance_payload,
               report.min_clearance_cable, report.min_clearance_quadrotor);
  std::fprintf(out, "  thrust, N:       %.2f .. %.2f   tilt max %.1f deg\n", report.min_thrust, report.max_thrust,
               report.max_tilt_deg);
  std::fprintf(out, "  payload:         speed max %.2f m/s  acceleration max %.2f m/s^2  a_z min %.2f m/s^2\n",
               report.max_speed, report.max_acceleration, report.min_vertical_acceleration);
  for (const std::string& failure : report.failures) std::fprintf(out, "  FAIL %s\n", failure.c_str());
}

}  // namespace autotrans::cli
