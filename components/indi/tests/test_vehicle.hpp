// The nominal vehicle of config/vehicle.yaml, read through the simulator's schema,
// as the INDI parameter structs (tests only).
#pragma once

#include <string>

#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/sim/vehicle.hpp"

namespace autotrans::indi::test_support {

inline sim::VehicleParams nominal_vehicle() {
  runtime::Params params(sim::vehicle_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
  return sim::vehicle_from(params);
}

inline PropellerParams propeller_of(const sim::VehicleParams& v) {
  PropellerParams p;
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

inline RateLoopParams rate_loop_of(const sim::VehicleParams& v) {
  RateLoopParams p;
  p.inertia = v.inertia;
  p.propeller = propeller_of(v);
  return p;
}

}  // namespace autotrans::indi::test_support
