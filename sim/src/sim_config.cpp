#include <cmath>

#include "autotrans/sim/simulator.hpp"

namespace autotrans::sim {

using runtime::ConfigError;

runtime::ParamSchema sim_schema() {
  runtime::ParamSchema s;
  const double big = 1e9;
  s.number("step_s", 0.001, 1e-5, 0.01, "integration step (RK4), s")
      .integer("seed", 1, 0, (int64_t{1} << 62), "seed of every random process")
      .number("added_mass", 0.0, -big, big, "unknown mass hooked onto the payload, kg")
      .number("added_mass_time", 0.0, 0.0, big, "when it is hooked on, s")
      .number("wind.mean_x", 0.0, -100, 100, "mean wind, world x, m/s")
      .number("wind.mean_y", 0.0, -100, 100, "mean wind, world y, m/s")
      .number("wind.mean_z", 0.0, -100, 100, "mean wind, world z, m/s")
      .number("wind.gust_sigma", 0.0, -big, big, "gust standard deviation per axis, m/s")
      .number("wind.gust_length", 20.0, -big, big, "Dryden length scale L, m")
      .number("aero.air_density", 1.225, -big, big, "kg/m^3")
      .number("aero.quad_drag_area", 0.02, -big, big, "C_d A of the quadrotor, m^2")
      .number("aero.payload_drag_area", 0.006, -big, big, "C_d A of the payload, m^2")
      .number("aero.rotor_drag_x", 0.08, -big, big, "linear rotor drag along body x, N/(m/s)")
      .number("aero.rotor_drag_y", 0.08, -big, big, "linear rotor drag along body y, N/(m/s)")
      .number("aero.rotor_drag_z", 0.0, -big, big, "linear rotor drag along body z, N/(m/s)")
      .number("mismatch.thrust_coefficient_scale", 1.0, -big, big, "true k_f / nominal")
      .number("mismatch.time_constant_scale", 1.0, -big, big, "true motor time constant / nominal")
      .number("mismatch.mount_offset_x", 0.01, -0.5, 0.5, "true cable mount - nominal, body x, m")
      .number("mismatch.mount_offset_y", -0.005, -0.5, 0.5, "true cable mount - nominal, body y, m")
      .number("mismatch.mount_offset_z", -0.03, -0.5, 0.5, "true cable mount - nominal, body z, m")
      .number("imu.rate_hz", 500, -big, big, "quadrotor IMU rate, Hz")
      .number("imu.gyro_noise_density", 1.7e-4, -big, big, "rad/s/sqrt(Hz)")
      .number("imu.gyro_bias_walk", 2.0e-5, -big, big, "rad/s^2/sqrt(Hz)")
      .number("imu.accel_noise_density", 2.0e-3, -big, big, "m/s^2/sqrt(Hz)")
      .number("imu.accel_bias_walk", 3.0e-3, -big, big, "m/s^3/sqrt(Hz)")
      .number("cable_imu.rate_hz", 250, -big, big, "cable IMU rate, Hz")
      .number("cable_imu.gyro_noise_density", 1.7e-4, -big, big, "rad/s/sqrt(Hz)")
      .number("cable_imu.gyro_bias_walk", 2.0e-5, -big, big, "rad/s^2/sqrt(Hz)")
      .number("cable_imu.accel_noise_density", 2.0e-3, -big, big, "m/s^2/sqrt(Hz)")
      .number("cable_imu.accel_bias_walk", 3.0e-3, -big, big, "m/s^3/sqrt(Hz)")
      .number("rotor_telemetry.rate_hz", 500, -big, big, "rotor speed telemetry rate, Hz")
      .number("rotor_telemetry.noise_rpm", 30, -big, big, "standard deviation, rpm")
      .number("rotor_telemetry.delay_s", 0.002, -big, big, "s")
      .number("mocap.rate_hz", 200, -big, big, "motion capture rate, Hz")
      .number("mocap.position_noise", 0.0005, -big, big, "m per axis")
      .number("mocap.attitude_noise_deg", 0.2, -big, big, "degrees per axis")
      .number("mocap.latency_s", 0.004, -big, big, "s")
      .number("faults.mocap_dropout_start_s", 0.0, -big, big, "no motion capture output from this time, s")
      .number("faults.mocap_dropout_duration_s", 0.0, -big, big, "for this long, s (0: no dropout)")
      .number("faults.mocap_outlier_time_s", 0.0, -big, big, "the first frame output from this time jumps, s")
      .number("faults.mocap_outlier_jump_x", 0.0, -big, big, "added to its quadrotor position, world x, m")
      .number("faults.mocap_outlier_jump_y", 0.0, -big, big, "world y, m (all three 0: no outlier)")
      .number("faults.mocap_outlier_jump_z", 0.0, -big, big, "world z, m")
      .number("faults.imu_dropout_start_s", 0.0, -big, big, "no quadrotor IMU sample from this time, s")
      .number("faults.imu_dropout_duration_s", 0.0, -big, big, "for this long, s (0: no dropout)")
      .number("faults.rotor_speeds_dropout_start_s", 0.0, -big, big, "no rotor speed telemetry from this time, s")
      .number("faults.rotor_speeds_dropout_duration_s", 0.0, -big, big, "for this long, s (0: no dropout)")
      .number("faults.push_start_s", 0.0, -big, big, "a force pushes the payload from this time, s ...")
      .number("faults.push_duration_s", 0.0, -big, big, "for this long, s (0: no push)")
      .number("faults.push_force_x", 0.0, -big, big, "the force, world x, N")
      .number("faults.push_force_y", 0.0, -big, big, "world y, N")
      .number("faults.push_force_z", 0.0, -big, big, "world z, N")
      // Read by autotrans-sim-bridge only: its own failsafe (bridge/failsafe), as a flight
      // controller's, when motor_command stops (docs/reliability.md, "INDI gone").
      .number("bridge_failsafe.motor_command_max_age_s", 0.1, 1e-3, 10, "an older motor_command is not applied, s")
      .number("bridge_failsafe.descent_speed", 0.5, 1e-3, 10, "the failsafe levels and descends at this speed, m/s")
      .number("bridge_failsafe.level_gain", 4.0, 1e-3, 100, "k_level, 1/s (level_hold.hpp)")
      .number("bridge_failsafe.velocity_gain", 4.0, 1e-3, 100, "vertical velocity k_d, 1/s")
      .number("bridge_failsafe.rate_p", 30, 1e-3, 1e4, "its rate PID's K_p, roll and pitch, 1/s (rate_pid.hpp)")
      .number("bridge_failsafe.rate_i", 150, 0, 1e5, "K_i, roll and pitch, 1/s^2")
      .number("bridge_failsafe.yaw_p", 5, 1e-3, 1e4, "K_p, yaw, 1/s")
      .number("bridge_failsafe.yaw_i", 10, 0, 1e5, "K_i, yaw, 1/s^2");
  add_depth_schema(s);
  return s;
}

SimParams sim_from(const runtime::Params& p) {
  auto fail = [&](const std::string& key, const std::string& message) -> void {
    throw ConfigError(p.origin(key), 0, key, message);
  };
  auto non_negative = [&](const std::string& key) {
    const double value = p.number(key);
    if (value < 0) fail(key, "must not be negative");
    return value;
  };
  auto positive = [&](const std::string& key) {
    const double value = p.number(key);
    if (!(value > 0)) fail(key, "must be positive");
    return value;
  };
  SimParams s;
  s.step = p.number("step_s");
  s.seed = static_cast<uint64_t>(p.integer("seed"));
  const double step_rate = 1.0 / s.step;
  // A sensor rate must divide the step rate so samples fall on steps.
  auto rate = [&](const std::string& key) {
    const double value = positive(key);
    const double ratio = step_rate / value;
    if (value > step_rate || std::abs(ratio - std::round(ratio)) > 1e-9)
      fail(key, "must divide the step rate " + std::to_string(step_rate) + " Hz");
    return value;
  };
  s.added_mass = p.number("added_mass");
  s.added_mass_time = p.number("added_mass_time");
  s.wind.mean = {p.number("wind.mean_x"), p.number("wind.mean_y"), p.number("wind.mean_z")};
  s.wind.gust_sigma = non_negative("wind.gust_sigma");
  s.wind.gust_length = positive("wind.gust_length");
  s.aero.air_density = positive("aero.air_density");
  s.aero.quad_drag_area = non_negative("aero.quad_drag_area");
  s.aero.payload_drag_area = non_negative("aero.payload_drag_area");
  s.aero.rotor_drag = {non_negative("aero.rotor_drag_x"), non_negative("aero.rotor_drag_y"),
                       non_negative("aero.rotor_drag_z")};
  s.thrust_coefficient_scale = positive("mismatch.thrust_coefficient_scale");
  s.time_constant_scale = positive("mismatch.time_constant_scale");
  s.mount_offset = {p.number("mismatch.mount_offset_x"), p.number("mismatch.mount_offset_y"),
                    p.number("mismatch.mount_offset_z")};
  for (auto [prefix, imu] : {std::pair<std::string, ImuNoise*>{"imu.", &s.imu}, {"cable_imu.", &s.cable_imu}}) {
    imu->rate_hz = rate(prefix + "rate_hz");
    imu->gyro_noise_density = non_negative(prefix + "gyro_noise_density");
    imu->gyro_bias_walk = non_negative(prefix + "gyro_bias_walk");
    imu->accel_noise_density = non_negative(prefix + "accel_noise_density");
    imu->accel_bias_walk = non_negative(prefix + "accel_bias_walk");
  }
  s.rotor_telemetry.rate_hz = rate("rotor_telemetry.rate_hz");
  s.rotor_telemetry.noise = non_negative("rotor_telemetry.noise_rpm") * vehicle::kRpmToRadPerSecond;
  s.rotor_telemetry.delay = non_negative("rotor_telemetry.delay_s");
  s.mocap.rate_hz = rate("mocap.rate_hz");
  s.mocap.position_noise = non_negative("mocap.position_noise");
  s.mocap.attitude_noise = non_negative("mocap.attitude_noise_deg") * M_PI / 180.0;
  s.mocap.latency = non_negative("mocap.latency_s");
  auto window = [&](const std::string& prefix) {
    return TimeWindow{non_negative(prefix + "start_s"), non_negative(prefix + "duration_s")};
  };
  s.mocap_faults.dropout = window("faults.mocap_dropout_");
  s.imu_dropout = window("faults.imu_dropout_");
  s.rotor_speeds_dropout = window("faults.rotor_speeds_dropout_");
  s.push_window = window("faults.push_");
  auto push = [&](const std::string& key) {
    const double value = p.number(key);
    if (std::abs(value) > 1000) fail(key, "must be within 1000 N");
    return value;
  };
  s.push_force = {push("faults.push_force_x"), push("faults.push_force_y"), push("faults.push_force_z")};
  s.mocap_faults.outlier_time = non_negative("faults.mocap_outlier_time_s");
  // A marker swap or a reflection moves a point by metres, not by kilometres; more is a typo.
  auto jump = [&](const std::string& key) {
    const double value = p.number(key);
    if (std::abs(value) > 100) fail(key, "must be within 100 m");
    return value;
  };
  s.mocap_faults.outlier_jump = {jump("faults.mocap_outlier_jump_x"), jump("faults.mocap_outlier_jump_y"),
                                 jump("faults.mocap_outlier_jump_z")};
  s.depth = depth_from(p, s.step);
  return s;
}

}  // namespace autotrans::sim
