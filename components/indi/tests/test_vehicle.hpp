// The nominal vehicle of config/vehicle.yaml, read through the simulator's schema,
// as the INDI parameter structs (tests only).
#pragma once

#include <string>

#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/control_reference/participant_config.hpp"
#include "autotrans/sim/vehicle.hpp"

namespace autotrans::indi::test_support {

// One conversion of config/vehicle.yaml for participants and tests alike.
inline sim::VehicleParams nominal_vehicle() { return control_reference::load_vehicle(AUTOTRANS_SOURCE_DIR "/config"); }
using control_reference::propeller_of;

inline RateLoopParams rate_loop_of(const sim::VehicleParams& v) {
  RateLoopParams p;
  p.inertia = v.inertia;
  p.propeller = propeller_of(v);
  return p;
}

}  // namespace autotrans::indi::test_support
