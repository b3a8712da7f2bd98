// The vehicle description: the one source of the quadrotor-cable-payload system's
// physical parameters and limits for every part of autotrans (planner, independent
// check, plots, controllers, estimator, simulator). Read at run time from a vehicle
// file (config/vehicle.yaml by default; a scenario or a mission may name another).
//
// Frames and units: SI throughout, world frame ENU (z up), body frame FLU; the file
// states rotor speeds in rpm and angles in degrees, and vehicle_from() converts the
// rotor speeds to rad/s. No DDS: Eigen and the parameter-file reader only.
//
// The default vehicle of ../shared/specs/scenario-v1.md ("Default vehicle") is the
// schema's defaults (default_vehicle()); config/vehicle.yaml holds the same values.
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"

namespace autotrans::vehicle {

// Rotors in the contract's order (docs/contract.md): 0 front-right, 1 rear-left,
// 2 front-left, 3 rear-right; 0 and 1 spin counter-clockwise seen from above.
struct RotorParams {
  double thrust_coefficient = 0;  // k_f, N / (rad/s)^2: f_i = k_f n_i^2
  double drag_coefficient = 0;    // k_m, N m / (rad/s)^2: yaw drag torque k_m n_i^2
  double arm_length = 0;          // a, m, from the centre of mass to each rotor axis
  double arm_angle = 0;           // beta, rad, between the body x axis and the front arms
  double time_constant = 0;       // tau_m, s: n_dot = (n_cmd - n) / tau_m
  double min_speed = 0;           // rad/s, lowest commanded speed while armed
  double max_speed = 0;           // rad/s
  double rotor_inertia = 0;       // J_p, kg m^2, spinning part of motor + propeller
};

struct Vehicle {
  double quad_mass = 0;                                   // m_Q, kg
  double payload_mass = 0;                                // m_L (nominal), kg
  double cable_length = 0;                                // l, m, mount point to payload centre
  double gravity = 9.81;                                  // g, m/s^2
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // J, kg m^2, body frame, principal axes
  Eigen::Vector3d cable_mount = Eigen::Vector3d::Zero();  // mount point, body frame, m from the CoM
  double quad_radius = 0;                                 // r_Q, m, collision sphere about x_Q
  double payload_radius = 0;                              // r_L, m, collision sphere about x_L
  double thrust_min = 0, thrust_max = 0;                  // N, collective thrust limits for planning
  double tilt_max_deg = 0;                                // largest tilt of the thrust axis from +z, deg
  double v_max = 0;                                       // payload speed limit, m/s
  double a_max = 0;                                       // payload acceleration limit, m/s^2
  double taut_margin = 0;                                 // taut cable: a_L.z >= -g + taut_margin, m/s^2
  RotorParams rotor;

  double tilt_max() const;  // rad
};

constexpr double kRpmToRadPerSecond = 2.0 * 3.14159265358979323846 / 60.0;

// Keys of a vehicle file, with defaults (the spec's default vehicle), ranges and units.
runtime::ParamSchema vehicle_schema();

// Converts and checks physical sense (positive masses, length, radii, inertia that
// satisfies the triangle inequality, ordered thrust and rotor limits, hover within the
// rotors' reach); throws runtime::ConfigError naming the file, line and key.
Vehicle vehicle_from(const runtime::Params& params);

// Reads a vehicle file, then the "key=value" overrides (origin "--set"); throws
// runtime::ConfigError (file, line, key) for an unknown key, a wrong type, a value out
// of range or without physical sense.
Vehicle load_vehicle_file(const std::string& path, const std::vector<std::string>& overrides = {});

// The schema's defaults: the spec's default vehicle.
Vehicle default_vehicle();

// The quantities a payload trajectory is planned for (what makes it valid for a vehicle:
// masses, cable length, gravity, radii, thrust, tilt, speed and acceleration limits, the
// taut-cable margin), by the vehicle file's key names. A trajectory file records them
// (docs/formats.md) so that a check against another vehicle is refused.
std::map<std::string, double> planning_record(const Vehicle& vehicle);

// One line per quantity of `record` that differs from `vehicle`'s (relative difference
// above 1e-9): "cable_length: planned for 1 m, this vehicle has 0.668 m". Keys of the
// record that are not planning quantities are listed as unknown. Empty: the same vehicle.
std::vector<std::string> planning_mismatches(const std::map<std::string, double>& record, const Vehicle& vehicle);

// For participants, which all fly one vehicle file (config/vehicle.yaml): throws
// runtime::ConfigError(origin, "vehicle") when the vehicle file a scenario names
// (`named_file`) differs from `flown` in a planning quantity, so a plan and a flight can
// never assume different cables or limits. Errors of the named file propagate.
void require_same_vehicle(const std::string& named_file, const Vehicle& flown, const std::string& origin);

}  // namespace autotrans::vehicle
