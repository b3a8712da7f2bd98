// A manoeuvre flown in-process (no DDS) on autotrans_sim with config/sim.yaml
// (noise, latency, unknown cable mount) and a chosen true motor time constant:
// a rate profile (roll and pitch doublets, a yaw-rate step) plus an attitude loop
// on the truth around the attitude that profile integrates to, an altitude PD, and
// the rate loop under test on the gyro and the measured rotor speeds. Tests only.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "autotrans/indi/rate_loop.hpp"
#include "autotrans/sim/simulator.hpp"
#include "test_vehicle.hpp"

namespace autotrans::indi::test_support {

inline sim::SimParams sim_params_from_config() {
  runtime::Params params(sim::sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return sim::sim_from(params);
}

// Rotor speed commands from (command, gyro, latest measured rotor speeds).
using Loop = std::function<Eigen::Vector4d(const RateCommand&, const Eigen::Vector3d&, const Eigen::Vector4d&)>;

struct ManoeuvreResult {
  Eigen::Vector3d rms_error = Eigen::Vector3d::Zero();  // RMS of omega_r - omega (truth) per axis, rad/s
  Eigen::Vector3d max_error = Eigen::Vector3d::Zero();  // largest |omega_r - omega| per axis after 0.5 s, rad/s
  double yaw_step_error = 0;  // mean |omega_r,z - omega_z| over the last 0.5 s of the yaw step, rad/s
  double max_tilt = 0;        // rad
  bool diverged = false;      // tilt > 1.2 rad, |omega| > 15 rad/s, 1 m off in height, or not finite
  double end_time = 0;        // s, when the run ended (diverged: when it was detected)
};

// The rate profile, rad/s: roll doublet +-amplitude at 1.0-1.6 s, pitch doublet at
// 2.0-2.6 s, yaw-rate step to 1 rad/s at 3.0-5.0 s, and both doublets together at
// 5.5-6.1 s while yawing back; 6.5 s in all.
inline Eigen::Vector3d profile_rates(double t, double amplitude) {
  auto doublet = [&](double start) {
    if (t >= start && t < start + 0.3) return amplitude;
    if (t >= start + 0.3 && t < start + 0.6) return -amplitude;
    return 0.0;
  };
  const double yaw = (t >= 3.0 && t < 5.0) ? 1.0 : 0.0;
  return Eigen::Vector3d(doublet(1.0) + doublet(5.5), doublet(2.0) + doublet(5.5), yaw);
}
constexpr double kManoeuvreEnd = 6.5;

// Called after every simulator step: (t, command, true state).
using Trace = std::function<void(double, const RateCommand&, const sim::PhysicsState&)>;

inline ManoeuvreResult fly_manoeuvre(const Loop& loop, double time_constant_scale, double amplitude = 1.5,
                                     double end = kManoeuvreEnd, const Trace& trace = nullptr) {
  const vehicle::Vehicle vehicle = nominal_vehicle();
  sim::SimParams params = sim_params_from_config();
  params.time_constant_scale = time_constant_scale;
  sim::Simulator simulator(vehicle, params);
  simulator.reset(Eigen::Vector3d(0, 0, 2), 0.0);
  const double total_mass = vehicle.quad_mass + vehicle.payload_mass, g = vehicle.gravity;
  const double hover_height = simulator.physics().state().quad_position.z();
  const double period = 1.0 / params.imu.rate_hz;
  Eigen::Vector4d speeds = simulator.physics().state().rotor_speeds;
  Eigen::Quaterniond reference = simulator.physics().state().quad_attitude;
  ManoeuvreResult result;
  Eigen::Vector3d squared_sum = Eigen::Vector3d::Zero();
  int samples = 0, yaw_samples = 0;
  RateCommand command;
  while (simulator.time() < end) {
    const double t = simulator.time();
    const sim::StepOutput out = simulator.step();
    if (out.rotor_speeds) speeds = *out.rotor_speeds;
    const sim::PhysicsState& s = simulator.physics().state();
    if (out.imu) {
      // Reference attitude: the profile's rates integrated in the body frame.
      const Eigen::Vector3d rates = profile_rates(t, amplitude);
      if (rates.norm() > 0) reference = reference * Eigen::Quaterniond(Eigen::AngleAxisd(rates.norm() * period, rates.normalized()));
      reference.normalize();
      Eigen::Quaterniond error = s.quad_attitude.conjugate() * reference;  // body to reference, in the body frame
      if (error.w() < 0) error.coeffs() *= -1;
      command.body_rates = rates + 2.0 * 6.0 * error.vec();
      const double vertical = -4.0 * (s.quad_position.z() - hover_height) - 3.0 * s.quad_velocity.z();
      command.collective_thrust =
          total_mass * (g + vertical) / std::max(0.5, (s.quad_attitude * Eigen::Vector3d::UnitZ()).z());
      simulator.set_rotor_command(loop(command, out.imu->angular_velocity, speeds));
    }
    if (trace) trace(simulator.time(), command, s);
    const Eigen::Vector3d rate_error = command.body_rates - s.body_rates;
    const double tilt = std::acos(std::clamp((s.quad_attitude * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    result.max_tilt = std::max(result.max_tilt, tilt);
    result.end_time = simulator.time();
    if (!s.body_rates.allFinite() || tilt > 1.2 || s.body_rates.norm() > 15.0 ||
        std::abs(s.quad_position.z() - hover_height) > 1.0) {
      result.diverged = true;
      break;
    }
    if (t >= 0.5) {
      squared_sum += rate_error.cwiseAbs2();
      result.max_error = result.max_error.cwiseMax(rate_error.cwiseAbs());
      ++samples;
    }
    if (t >= 4.5 && t < 5.0) {
      result.yaw_step_error += std::abs(rate_error.z());
      ++yaw_samples;
    }
  }
  if (samples > 0) result.rms_error = (squared_sum / samples).cwiseSqrt();
  if (yaw_samples > 0) result.yaw_step_error /= yaw_samples;
  return result;
}

}  // namespace autotrans::indi::test_support
