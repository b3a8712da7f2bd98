// The nominal vehicle of config/vehicle.yaml as the INDI parameter structs (tests only).
#pragma once

#include <string>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::indi::test_support {

inline vehicle::Vehicle nominal_vehicle() {
  return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
}
using control_config::propeller_of;
using control_config::rate_loop_of;

// INDI on the nominal vehicle with the library's defaults, at 500 Hz.
inline IndiParams indi_params_of(const vehicle::Vehicle& vehicle, const ButterworthParams& filter = {10.0, 500.0}) {
  IndiParams params;
  params.loop = rate_loop_of(vehicle);
  params.filter = filter;
  return params;
}

}  // namespace autotrans::indi::test_support
