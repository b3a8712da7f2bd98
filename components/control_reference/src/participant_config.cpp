#include "autotrans/control_reference/participant_config.hpp"

#include <cstdio>

namespace autotrans::control_reference {

runtime::Params load_participant_params(const runtime::ParamSchema& schema, const std::string& default_file,
                                        std::vector<std::string>& args) {
  std::string file = default_file;
  std::vector<std::string> sets, rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if ((args[i] == "--config" || args[i] == "--set") && !has_value)
      throw runtime::ConfigError("", 0, args[i], "needs a value");
    if (args[i] == "--config") {
      file = args[++i];
    } else if (args[i] == "--set") {
      sets.push_back(args[++i]);
    } else {
      rest.push_back(args[i]);
    }
  }
  args = rest;
  runtime::Params params(schema);
  params.load_file(file);
  for (const auto& assignment : sets) params.set_from_string(assignment, "--set");
  return params;
}

int participant_main(const char* program, int argc, char** argv,
                     const std::function<int(std::vector<std::string>)>& run) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const runtime::ConfigError& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 1;
  }
}

sim::VehicleParams load_vehicle(const std::string& config_dir) {
  runtime::Params params(sim::vehicle_schema());
  params.load_file(config_dir + "/vehicle.yaml");
  return sim::vehicle_from(params);
}

indi::PropellerParams propeller_of(const sim::VehicleParams& v) {
  indi::PropellerParams p;
  p.thrust_coefficient = v.rotor.thrust_coefficient;
  p.drag_coefficient = v.rotor.drag_coefficient;
  p.arm_length = v.rotor.arm_length;
  p.arm_angle = v.rotor.arm_angle;
  p.rotor_inertia = v.rotor.rotor_inertia;
  p.time_constant = v.rotor.time_constant;
  p.min_speed = v.rotor.min_speed;
  p.max_speed = v.rotor.max_speed;
  return p;
}

nmpc::ModelParams model_of(const sim::VehicleParams& v) {
  nmpc::ModelParams m;
  m.quad_mass = v.quad_mass;
  m.payload_mass = v.payload_mass;
  m.cable_length = v.cable_length;
  m.gravity = v.gravity;
  return m;
}

}  // namespace autotrans::control_reference
