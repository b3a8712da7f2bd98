// Parameter files (components/runtime params.hpp): every participant's YAML, read
// against its schema; here the vehicle's (config/vehicle.yaml: vehicle::vehicle_from, from
// which components/control_config copies the control models' fields) and the
// simulator's (config/sim.yaml: sim::sim_from), the two a user edits most. An input is a file's bytes; each of its
// lines with a '=' and no '#' is also tried as a `--set key=value` on the vehicle. Any input must load or be
// refused with a ConfigError (file, line, key); what loads must be finite.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "autotrans/runtime/params.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/vehicle/vehicle.hpp"
#include "fuzz_input.hpp"

using namespace autotrans;

namespace {

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    std::fprintf(stderr, "accepted a non-finite %s\n", what);
    std::abort();
  }
}

void check_vehicle(const vehicle::Vehicle& v) {
  require_finite(v.quad_mass + v.payload_mass + v.cable_length + v.gravity + v.inertia.sum() + v.cable_mount.sum() +
                     v.quad_radius + v.payload_radius + v.thrust_min + v.thrust_max + v.tilt_max_deg + v.v_max +
                     v.a_max + v.taut_margin,
                 "vehicle quantity");
  require_finite(v.rotor.thrust_coefficient + v.rotor.drag_coefficient + v.rotor.arm_length + v.rotor.arm_angle +
                     v.rotor.time_constant + v.rotor.min_speed + v.rotor.max_speed + v.rotor.rotor_inertia,
                 "rotor quantity");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const runtime::ParamSchema vehicle_schema = vehicle::vehicle_schema(), sim_schema = sim::sim_schema();
  const std::string path = fuzz::as_file(data, size, "params.yaml");
  try {
    runtime::Params params(vehicle_schema);
    params.load_file(path);
    check_vehicle(vehicle::vehicle_from(params));
    (void)params.describe();
  } catch (const runtime::ConfigError&) {
  }
  try {
    runtime::Params params(sim_schema);
    params.load_file(path);
    (void)sim::sim_from(params);
  } catch (const runtime::ConfigError&) {
  }
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  runtime::Params overrides(vehicle_schema);
  for (std::string line; std::getline(lines, line);) {
    // Not the YAML's comment lines: "did you mean" (an edit distance to every key) is slow
    // instrumented, and they add nothing.
    if (line.find('=') == std::string::npos || line.find('#') != std::string::npos) continue;
    try {
      overrides.set_from_string(line, "--set");
    } catch (const runtime::ConfigError&) {
    }
  }
  try {
    check_vehicle(vehicle::vehicle_from(overrides));
  } catch (const runtime::ConfigError&) {
  }
  return 0;
}
