// Configuration shared by the control participants (nmpc, estimator, indi), DDS-free:
// their parameter file read against a schema (config/<name>.yaml, or the file after
// --config), then every `--set key=value` (unknown key, wrong type or range = a
// runtime::ConfigError with file, line and key); and the nominal vehicle of
// config/vehicle.yaml as the libraries' parameter structs (SI units).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "autotrans/indi/propeller_model.hpp"
#include "autotrans/nmpc/model.hpp"
#include "autotrans/runtime/params.hpp"
#include "autotrans/sim/vehicle.hpp"

namespace autotrans::control_reference {

// Consumes --config FILE and --set key=value from args (the rest stays).
runtime::Params load_participant_params(const runtime::ParamSchema& schema, const std::string& default_file,
                                        std::vector<std::string>& args);

// main() of a participant: runs run(arguments after argv[0]); a ConfigError is
// printed as "<program>: <what>" and exits 2, any other exception exits 1.
int participant_main(const char* program, int argc, char** argv,
                     const std::function<int(std::vector<std::string>)>& run);

// config/vehicle.yaml under config_dir.
sim::VehicleParams load_vehicle(const std::string& config_dir);
indi::PropellerParams propeller_of(const sim::VehicleParams& vehicle);
nmpc::ModelParams model_of(const sim::VehicleParams& vehicle);

}  // namespace autotrans::control_reference
