// The simulated vehicle: the physics of the true vehicle (the nominal one of
// config/vehicle.yaml plus the mismatches and disturbances of config/sim.yaml),
// stepped at a fixed rate, with the sensors a real vehicle has. No DDS here;
// bridge/sim puts it on the bus, `autotrans sim` runs it headless.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "autotrans/runtime/params.hpp"
#include "autotrans/sim/depth_camera.hpp"
#include "autotrans/sim/disturbances.hpp"
#include "autotrans/sim/physics.hpp"
#include "autotrans/sim/sensors.hpp"

namespace autotrans::sim {

struct MocapNoise {
  double rate_hz = 200;
  double position_noise = 0;   // m, standard deviation per axis
  double attitude_noise = 0;   // rad, per axis of a small rotation
  double latency = 0;          // s
};

// When a fault acts (config/sim.yaml `faults.*`): over [start, start + duration); zero
// duration: never. A sensor dropout outputs no sample in it; the samples are still drawn,
// so a faulted run differs from a clean one of the same seed in exactly these samples.
struct TimeWindow {
  double start = 0;     // s
  double duration = 0;  // s
  // t: the output time with half a step of tolerance (times are given in seconds, steps counted).
  bool covers(double t) const { return t >= start && t < start + duration; }
};

// Faults injected into the motion-capture stream (config/sim.yaml `faults.*`), to test
// what reads it. Both act on the frames by the time a frame is output (becomes
// available; it describes `latency` earlier), and neither changes the noise drawn for
// any frame, so a faulted run differs from a clean one of the same seed in exactly these
// frames. Off by default.
struct MocapFaults {
  TimeWindow dropout;
  double outlier_time = 0;      // s
  // m, world: added to the quadrotor position of the first frame output at or after
  // outlier_time (after a dropout that covers that time, the first frame after it); zero: none.
  Eigen::Vector3d outlier_jump = Eigen::Vector3d::Zero();
};

struct RotorTelemetryNoise {
  double rate_hz = 500;
  double noise = 0;            // rad/s, standard deviation
  double delay = 0;            // s
};

struct SimParams {
  double step = 0.001;         // s
  uint64_t seed = 1;
  double added_mass = 0;       // kg, hooked onto the payload at added_mass_time
  double added_mass_time = 0;  // s
  WindParams wind;
  Aerodynamics aero;
  double thrust_coefficient_scale = 1;  // true k_f / nominal
  double time_constant_scale = 1;       // true tau_m / nominal
  Eigen::Vector3d mount_offset = Eigen::Vector3d::Zero();  // true mount - nominal, body, m
  ImuNoise imu, cable_imu;
  RotorTelemetryNoise rotor_telemetry;
  MocapNoise mocap;
  MocapFaults mocap_faults;
  TimeWindow imu_dropout;             // the quadrotor IMU (the cable IMU goes on)
  TimeWindow rotor_speeds_dropout;    // the rotor speed telemetry
  // A push on the payload (a hand, a collision, a gust on the load alone): this force,
  // N, world frame, acts on the payload over [start, start + duration).
  TimeWindow push_window;
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();
  DepthCameraParams depth;
};

runtime::ParamSchema sim_schema();
// Checks physical sense (positive rates dividing the step rate, non-negative noise);
// throws ConfigError naming the key.
SimParams sim_from(const runtime::Params& params);

// The full state of the system (truth(); the state estimator's output has the same fields).
struct StateEstimate {
  double stamp = 0;  // s, the time it describes
  Eigen::Vector3d quad_position, quad_velocity, quad_acceleration;
  Eigen::Quaterniond quad_attitude;
  Eigen::Vector3d body_rates;
  Eigen::Vector3d payload_position, payload_velocity, payload_acceleration;
  Eigen::Vector3d cable_direction, cable_direction_rate;
};

// One motion-capture frame: the quadrotor's pose and the payload's position, with
// noise; `stamp` is the time it describes (it becomes available `latency` later).
struct MocapReading {
  double stamp = 0;  // s
  Eigen::Vector3d quad_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond quad_attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d payload_position = Eigen::Vector3d::Zero();
};

// What became available during one step.
struct StepOutput {
  StepInfo physics;
  std::optional<ImuReading> imu;                 // body frame
  std::optional<ImuReading> cable_imu;           // cable frame (docs/simulator.md)
  std::optional<Eigen::Vector4d> rotor_speeds;   // rad/s, measured
  std::optional<MocapReading> mocap;             // motion capture, delayed by its latency
};

class Simulator {
 public:
  Simulator(const vehicle::Vehicle& nominal, const SimParams& params);

  // At rest, cable hanging, payload at payload_position, rotors at hover speed.
  void reset(const Eigen::Vector3d& payload_position, double yaw);
  void set_rotor_command(const Eigen::Vector4d& command) { command_ = command; }
  const Eigen::Vector4d& rotor_command() const { return command_; }
  StepOutput step();

  double time() const { return static_cast<double>(steps_) * params_.step; }
  uint64_t steps() const { return steps_; }
  const Physics& physics() const { return physics_; }
  Physics& physics() { return physics_; }
  const SimParams& params() const { return params_; }
  const vehicle::Vehicle& true_vehicle() const { return true_vehicle_; }
  const Eigen::Vector3d& wind() const { return wind_velocity_; }
  // The exact state, as ground truth.
  StateEstimate truth() const;

 private:
  static vehicle::Vehicle make_true_vehicle(const vehicle::Vehicle& nominal, const SimParams& params);
  bool due(double rate_hz) const;

  SimParams params_;
  vehicle::Vehicle true_vehicle_;
  Physics physics_;
  Wind wind_;
  ImuModel imu_, cable_imu_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  DelayLine<MocapReading> mocap_delay_;
  DelayLine<Eigen::Vector4d> rotor_delay_;
  Eigen::Vector4d command_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d wind_velocity_ = Eigen::Vector3d::Zero();
  uint64_t steps_ = 0;
  bool mass_added_ = false;
  bool outlier_done_ = false;
};

// The cable frame of the cable IMU: z from the payload up the cable (-rho), x the
// world x axis made orthogonal to it (world y when the cable lies along x).
Eigen::Matrix3d cable_frame(const Eigen::Vector3d& cable_direction);

}  // namespace autotrans::sim
