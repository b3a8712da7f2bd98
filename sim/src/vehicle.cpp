#include "autotrans/sim/vehicle.hpp"

#include <cmath>

namespace autotrans::sim {

using runtime::ConfigError;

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

VehicleParams vehicle_from(const runtime::Params& p) {
  auto positive = [&](const std::string& key) {
    const double value = p.number(key);
    if (!(value > 0)) throw ConfigError(p.origin(key), 0, key, "must be positive (got " + std::to_string(value) + ")");
    return value;
  };
  VehicleParams v;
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
  v.tilt_max = p.number("tilt_max_deg") * M_PI / 180.0;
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
                      "the rotors cannot lift the vehicle (" + std::to_string(max_thrust) + " N for " +
                          std::to_string(weight) + " N weight)");
  return v;
}

}  // namespace autotrans::sim
