// Test support: flies the simulator (config/vehicle.yaml + config/sim.yaml, sensor
// noise, latency, drag and offset cable mount) in-process and records, step by step,
// what a state estimator would receive (quadrotor IMU, cable IMU, the motion capture
// part of the measured state) together with the exact state the sensors sampled.
//
// The flight: hover (the true cable mount offset by config/sim.yaml's mismatch, or by
// FlightSpec::mount_offset), then a horizontal circle of radius 1 m at 1.5 rad/s (1.5 m/s)
// entered with a velocity step, which sets the payload swinging. Control (on the
// truth, so the estimate under test cannot disturb the flight): position PD on the
// total mass, thrust direction and zero yaw to an attitude, attitude error to body
// rates, the INDI rate loop on the measured gyro and rotor speeds.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/state_estimator/state_estimator.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::state_estimator::test_support {

inline vehicle::Vehicle nominal_vehicle() {
  return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
}

inline sim::SimParams sim_params() {
  runtime::Params params(sim::sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return sim::sim_from(params);
}

// The estimator's parameters for a vehicle: defaults plus the vehicle's geometry.
inline StateEstimatorParams estimator_params(const vehicle::Vehicle& v) {
  StateEstimatorParams p;
  p.cable_mount = v.cable_mount;
  p.cable_length = v.cable_length;
  p.gravity = v.gravity;
  return p;
}

// What became available in one simulator step, and the state it started from.
struct FlightStep {
  double time = 0;              // s, start of the step: the stamp of the IMU samples
  sim::StateEstimate truth;     // exact, at `time` (what the sensors sampled)
  std::optional<ImuSample> imu, cable_imu;
  std::optional<MocapSample> mocap;  // stamped with the time it describes (time - latency)
};

struct FlightSpec {
  double duration = 12.0;       // s
  double circle_start = 1.0;    // s
  double radius = 1.0;          // m
  double rate = 1.5;            // rad/s
  std::optional<uint64_t> seed; // default: config/sim.yaml's
  std::optional<Eigen::Vector3d> mount_offset;  // true cable mount - nominal, body, m; default: config/sim.yaml's
  double push_start = 0, push_duration = 0;     // s: a push on the payload (config/sim.yaml faults.push_*) ...
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();  // ... of this force, world, N
};

inline std::vector<FlightStep> fly(const FlightSpec& spec) {
  const vehicle::Vehicle vehicle = nominal_vehicle();
  sim::SimParams params = sim_params();
  if (spec.seed) params.seed = *spec.seed;
  if (spec.mount_offset) params.mount_offset = *spec.mount_offset;
  params.push_window = {spec.push_start, spec.push_duration};
  params.push_force = spec.push_force;
  sim::Simulator simulator(vehicle, params);
  simulator.reset(Eigen::Vector3d(0, 0, 1.5), 0.0);

  indi::IndiParams indi_params;
  indi_params.loop = control_config::rate_loop_of(vehicle);
  indi::IndiController rate_loop(indi_params);
  const double total_mass = vehicle.quad_mass + vehicle.payload_mass, g = vehicle.gravity;
  const Eigen::Vector3d start = simulator.physics().state().quad_position;
  const Eigen::Vector3d center = start - Eigen::Vector3d(spec.radius, 0, 0);
  Eigen::Vector4d rotor_speeds = simulator.physics().state().rotor_speeds;

  std::vector<FlightStep> steps;
  steps.reserve(static_cast<std::size_t>(spec.duration / params.step) + 2);
  while (simulator.time() < spec.duration) {
    FlightStep step;
    step.time = simulator.time();
    step.truth = simulator.truth();
    const sim::StepOutput out = simulator.step();
    if (out.rotor_speeds) rotor_speeds = *out.rotor_speeds;
    if (out.imu) step.imu = ImuSample{step.time, out.imu->angular_velocity, out.imu->linear_acceleration};
    if (out.cable_imu)
      step.cable_imu = ImuSample{step.time, out.cable_imu->angular_velocity, out.cable_imu->linear_acceleration};
    if (out.mocap) {
      MocapSample m;
      m.stamp = out.mocap->stamp;
      m.quad_position = out.mocap->quad_position;
      m.quad_attitude = out.mocap->quad_attitude;
      m.payload_position = out.mocap->payload_position;
      step.mocap = m;
    }
    if (out.imu) {
      const double t = simulator.time();
      Eigen::Vector3d p_ref = start, v_ref = Eigen::Vector3d::Zero(), a_ref = Eigen::Vector3d::Zero();
      if (t >= spec.circle_start) {
        const double phase = spec.rate * (t - spec.circle_start), c = std::cos(phase), s = std::sin(phase);
        p_ref = center + spec.radius * Eigen::Vector3d(c, s, 0);
        v_ref = spec.radius * spec.rate * Eigen::Vector3d(-s, c, 0);
        a_ref = -spec.radius * spec.rate * spec.rate * Eigen::Vector3d(c, s, 0);
      }
      const sim::PhysicsState& x = simulator.physics().state();
      const Eigen::Vector3d force =
          total_mass * (a_ref + 4.0 * (p_ref - x.quad_position) + 3.5 * (v_ref - x.quad_velocity) +
                        g * Eigen::Vector3d::UnitZ());
      const Eigen::Vector3d z_axis = force.normalized();
      const Eigen::Vector3d y_axis = z_axis.cross(Eigen::Vector3d::UnitX()).normalized();
      Eigen::Matrix3d desired;
      desired << y_axis.cross(z_axis), y_axis, z_axis;
      Eigen::Quaterniond error = x.quad_attitude.conjugate() * Eigen::Quaterniond(desired);
      if (error.w() < 0) error.coeffs() *= -1;
      indi::RateCommand command;
      command.body_rates = 2.0 * 6.0 * error.vec();
      command.collective_thrust = force.dot(x.quad_attitude * Eigen::Vector3d::UnitZ());
      simulator.set_rotor_command(
          rate_loop.update(command, out.imu->angular_velocity, rotor_speeds).allocation.rotor_speeds);
    }
    steps.push_back(step);
  }
  return steps;
}

// Feeds one step to the estimator in arrival order (IMU, cable IMU, late motion capture).
inline void feed(StateEstimator& estimator, const FlightStep& step) {
  if (step.imu) estimator.add_imu(*step.imu);
  if (step.cable_imu) estimator.add_cable_imu(*step.cable_imu);
  if (step.mocap) estimator.add_mocap(*step.mocap);
}

}  // namespace autotrans::state_estimator::test_support
