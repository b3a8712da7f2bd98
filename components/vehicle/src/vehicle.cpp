#include "autotrans/vehicle/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>

namespace autotrans::vehicle {

using runtime::ConfigError;

namespace {

// The planning quantities: key, unit, member. One table for planning_record() and
// planning_mismatches(), so the two cannot disagree on a key.
struct PlanningQuantity {
  const char* key;
  const char* unit;
  double Vehicle::*member;
};
constexpr PlanningQuantity kPlanningQuantities[] = {
    {"quad_mass", "kg", &Vehicle::quad_mass},
    {"payload_mass", "kg", &Vehicle::payload_mass},
    {"cable_length", "m", &Vehicle::cable_length},
    {"gravity", "m/s^2", &Vehicle::gravity},
    {"quad_radius", "m", &Vehicle::quad_radius},
    {"payload_radius", "m", &Vehicle::payload_radius},
    {"thrust_min", "N", &Vehicle::thrust_min},
    {"thrust_max", "N", &Vehicle::thrust_max},
    {"tilt_max_deg", "deg", &Vehicle::tilt_max_deg},
    {"v_max", "m/s", &Vehicle::v_max},
    {"a_max", "m/s^2", &Vehicle::a_max},
    {"taut_margin", "m/s^2", &Vehicle::taut_margin},
};

std::string shortest(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  for (int digits = 1; digits <= 17; ++digits) {
    char candidate[32];
    std::snprintf(candidate, sizeof candidate, "%.*g", digits, value);
    if (std::strtod(candidate, nullptr) == value) return candidate;
  }
  return text;
}

}  // namespace

double Vehicle::tilt_max() const { return tilt_max_deg * 3.14159265358979323846 / 180.0; }

runtime::ParamSchema vehicle_schema() {
  runtime::ParamSchema s;
  const double inf = 1e12;
  s.number("quad_mass", 1.150, -inf, inf, "quadrotor mass m_Q, kg")
      .number("payload_mass", 0.283, -inf, inf, "nominal payload mass m_L, kg")
      .number("cable_length", 0.668, -inf, inf, "cable length l, m")
      .number("gravity", 9.81, 0.0, 100.0, "gravitational acceleration, m/s^2")
      .number("inertia.xx", 2.64e-3, -inf, inf, "J_xx, kg m^2")
      .number("inertia.yy", 2.64e-3, -inf, inf, "J_yy, kg m^2")
      .number("inertia.zz", 4.96e-3, -inf, inf, "J_zz, kg m^2")
      .number("cable_mount.x", 0.0, -1.0, 1.0, "cable mount, body x, m from the centre of mass")
      .number("cable_mount.y", 0.0, -1.0, 1.0, "cable mount, body y, m")
      .number("cable_mount.z", 0.0, -1.0, 1.0, "cable mount, body z, m")
      .number("quad_radius", 0.18, -inf, inf, "quadrotor collision sphere radius, m")
      .number("payload_radius", 0.12, -inf, inf, "payload collision sphere radius, m")
      .number("thrust_min", 0.5, -inf, inf, "lowest collective thrust for planning, N")
      .number("thrust_max", 40.0, -inf, inf, "highest collective thrust for planning, N")
      .number("tilt_max_deg", 60.0, 0.0, 90.0, "largest tilt of the thrust axis, degrees")
      .number("v_max", 3.0, -inf, inf, "payload speed limit, m/s (a scenario's limits.v_max overrides it)")
      .number("a_max", 4.0, -inf, inf, "payload acceleration limit, m/s^2 (a scenario's limits.a_max overrides it)")
      .number("taut_margin", 0.5, -inf, inf, "taut cable: payload a_z >= -g + taut_margin, m/s^2")
      .number("rotor.thrust_coefficient_rpm", 8.98132e-9, -inf, inf, "k_f, N/rpm^2")
      .number("rotor.drag_coefficient_rpm", 1.3e-10, -inf, inf, "k_m, N m/rpm^2")
      .number("rotor.arm_length", 0.26, -inf, inf, "arm length a, m")
      .number("rotor.arm_angle_deg", 45.0, 0.0, 90.0, "arm angle beta from body x, degrees")
      .number("rotor.time_constant", 0.0333, -inf, inf, "motor time constant, s")
      .number("rotor.min_rpm", 1200.0, -inf, inf, "lowest rotor speed while armed, rpm")
      .number("rotor.max_rpm", 45000.0, -inf, inf, "highest rotor speed, rpm")
      .number("rotor.inertia", 2.0e-5, -inf, inf, "rotor + propeller inertia J_p, kg m^2");
  return s;
}

Vehicle vehicle_from(const runtime::Params& p) {
  auto positive = [&](const std::string& key) {
    const double value = p.number(key);
    if (!(value > 0)) throw ConfigError(p.origin(key), 0, key, "must be positive (got " + shortest(value) + ")");
    return value;
  };
  Vehicle v;
  v.quad_mass = positive("quad_mass");
  v.payload_mass = positive("payload_mass");
  v.cable_length = positive("cable_length");
  v.gravity = p.number("gravity");
  v.inertia = Eigen::Vector3d(positive("inertia.xx"), positive("inertia.yy"), positive("inertia.zz")).asDiagonal();
  // A physical inertia satisfies the triangle inequality of its principal moments.
  const double a = v.inertia(0, 0), b = v.inertia(1, 1), c = v.inertia(2, 2);
  if (a + b < c || a + c < b || b + c < a)
    throw ConfigError(p.origin("inertia.zz"), 0, "inertia", "principal moments violate the triangle inequality");
  v.cable_mount = {p.number("cable_mount.x"), p.number("cable_mount.y"), p.number("cable_mount.z")};
  v.quad_radius = positive("quad_radius");
  v.payload_radius = positive("payload_radius");
  v.thrust_min = p.number("thrust_min");
  v.thrust_max = positive("thrust_max");
  if (v.thrust_min < 0 || v.thrust_min >= v.thrust_max)
    throw ConfigError(p.origin("thrust_min"), 0, "thrust_min", "must be in [0, thrust_max)");
  v.tilt_max_deg = p.number("tilt_max_deg");
  if (!(v.tilt_max_deg > 0))
    throw ConfigError(p.origin("tilt_max_deg"), 0, "tilt_max_deg", "must be positive");
  v.v_max = positive("v_max");
  v.a_max = positive("a_max");
  v.taut_margin = positive("taut_margin");
  if (v.taut_margin >= v.gravity)
    throw ConfigError(p.origin("taut_margin"), 0, "taut_margin", "must be below gravity (the payload could not hang)");
  const double rpm2 = 1.0 / (kRpmToRadPerSecond * kRpmToRadPerSecond);
  v.rotor.thrust_coefficient = positive("rotor.thrust_coefficient_rpm") * rpm2;
  v.rotor.drag_coefficient = positive("rotor.drag_coefficient_rpm") * rpm2;
  v.rotor.arm_length = positive("rotor.arm_length");
  v.rotor.arm_angle = p.number("rotor.arm_angle_deg") * M_PI / 180.0;
  v.rotor.time_constant = positive("rotor.time_constant");
  v.rotor.min_speed = p.number("rotor.min_rpm") * kRpmToRadPerSecond;
  v.rotor.max_speed = positive("rotor.max_rpm") * kRpmToRadPerSecond;
  if (v.rotor.min_speed < 0 || v.rotor.min_speed >= v.rotor.max_speed)
    throw ConfigError(p.origin("rotor.min_rpm"), 0, "rotor.min_rpm", "must be in [0, rotor.max_rpm)");
  v.rotor.rotor_inertia = p.number("rotor.inertia");
  if (v.rotor.rotor_inertia < 0) throw ConfigError(p.origin("rotor.inertia"), 0, "rotor.inertia", "must not be negative");
  const double weight = (v.quad_mass + v.payload_mass) * v.gravity;
  const double max_thrust = 4 * v.rotor.thrust_coefficient * v.rotor.max_speed * v.rotor.max_speed;
  if (max_thrust <= weight)
    throw ConfigError(p.origin("rotor.max_rpm"), 0, "rotor.max_rpm",
                      "the rotors cannot lift the vehicle (" + shortest(max_thrust) + " N for " + shortest(weight) +
                          " N weight)");
  if (v.thrust_max <= weight)
    throw ConfigError(p.origin("thrust_max"), 0, "thrust_max",
                      "cannot hover: " + shortest(v.thrust_max) + " N for " + shortest(weight) + " N weight");
  return v;
}

Vehicle load_vehicle_file(const std::string& path, const std::vector<std::string>& overrides) {
  runtime::Params params(vehicle_schema());
  params.load_file(path);
  for (const std::string& assignment : overrides) params.set_from_string(assignment, "--set");
  return vehicle_from(params);
}

Vehicle default_vehicle() {
  // Built once: tests, benchmarks and FamilyOptions' default ask for it often.
  static const Vehicle vehicle = vehicle_from(runtime::Params(vehicle_schema()));
  return vehicle;
}

std::map<std::string, double> planning_record(const Vehicle& vehicle) {
  std::map<std::string, double> record;
  for (const PlanningQuantity& q : kPlanningQuantities) record[q.key] = vehicle.*q.member;
  return record;
}

std::vector<std::string> planning_mismatches(const std::map<std::string, double>& record, const Vehicle& vehicle) {
  std::vector<std::string> lines;
  for (const PlanningQuantity& q : kPlanningQuantities) {
    const auto it = record.find(q.key);
    if (it == record.end()) continue;  // not recorded (a record from a writer that knew fewer quantities)
    const double planned = it->second, actual = vehicle.*q.member;
    if (std::abs(planned - actual) > 1e-9 * std::max(std::abs(planned), std::abs(actual)))
      lines.push_back(std::string(q.key) + ": planned for " + shortest(planned) + " " + q.unit +
                      ", this vehicle has " + shortest(actual) + " " + q.unit);
  }
  for (const auto& [key, value] : record) {
    bool known = false;
    for (const PlanningQuantity& q : kPlanningQuantities) known = known || key == q.key;
    if (!known) lines.push_back(key + ": not a planning quantity of this vehicle description");
  }
  return lines;
}

void require_same_vehicle(const std::string& named_file, const Vehicle& flown, const std::string& origin) {
  const auto mismatches = planning_mismatches(planning_record(load_vehicle_file(named_file)), flown);
  if (!mismatches.empty())
    throw ConfigError(origin, 0, "vehicle",
                      "names " + named_file + ", another vehicle than the one flown (config/vehicle.yaml): " +
                          mismatches.front());
}

}  // namespace autotrans::vehicle
