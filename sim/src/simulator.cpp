#include "autotrans/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>

namespace autotrans::sim {

namespace {

const Eigen::Vector3d kUp(0, 0, 1);

size_t delay_steps(double delay, double step) { return static_cast<size_t>(std::llround(delay / step)); }

}  // namespace

Eigen::Matrix3d cable_frame(const Eigen::Vector3d& cable_direction) {
  const Eigen::Vector3d z = -cable_direction.normalized();
  Eigen::Vector3d reference = Eigen::Vector3d::UnitX();
  if (std::abs(z.dot(reference)) > 0.9) reference = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (reference - reference.dot(z) * z).normalized();
  Eigen::Matrix3d frame;
  frame << x, z.cross(x), z;
  return frame;  // columns: cable axes in world
}

vehicle::Vehicle Simulator::make_true_vehicle(const vehicle::Vehicle& nominal, const SimParams& params) {
  vehicle::Vehicle v = nominal;
  v.rotor.thrust_coefficient *= params.thrust_coefficient_scale;
  v.rotor.time_constant *= params.time_constant_scale;
  v.cable_mount += params.mount_offset;
  if (params.added_mass_time <= 0) v.payload_mass += params.added_mass;
  if (!(v.payload_mass + params.added_mass > 0))
    throw runtime::ConfigError("", 0, "added_mass", "leaves the payload without positive mass");
  return v;
}

Simulator::Simulator(const vehicle::Vehicle& nominal, const SimParams& params)
    : params_(params),
      true_vehicle_(make_true_vehicle(nominal, params)),
      physics_(true_vehicle_, params.aero),
      // Independent streams per random process, all from one seed.
      wind_(params.wind, params.seed * 8 + 0),
      imu_(params.imu, params.seed * 8 + 1),
      cable_imu_(params.cable_imu, params.seed * 8 + 2),
      random_(params.seed * 8 + 3),
      mocap_delay_(delay_steps(params.mocap.latency, params.step)),
      rotor_delay_(delay_steps(params.rotor_telemetry.delay, params.step)) {
  mass_added_ = params.added_mass_time <= 0;
}

void Simulator::reset(const Eigen::Vector3d& payload_position, double yaw) {
  physics_.reset_hanging(payload_position, yaw, Eigen::Vector4d::Zero());
  PhysicsState s = physics_.state();
  s.rotor_speeds = physics_.hover_rotor_speeds();
  physics_.set_state(s);
  command_ = s.rotor_speeds;
}

bool Simulator::due(double rate_hz) const {
  const uint64_t every = static_cast<uint64_t>(std::llround(1.0 / (rate_hz * params_.step)));
  return steps_ % every == 0;
}

StateEstimate Simulator::truth() const {
  const PhysicsState& s = physics_.state();
  StateEstimate e;
  e.stamp = time();
  e.quad_position = s.quad_position;
  e.quad_velocity = s.quad_velocity;
  e.quad_acceleration = physics_.quad_acceleration();
  e.quad_attitude = s.quad_attitude;
  e.body_rates = s.body_rates;
  e.payload_position = s.payload_position;
  e.payload_velocity = s.payload_velocity;
  e.payload_acceleration = physics_.payload_acceleration();
  const Eigen::Vector3d mount = physics_.mount_position();
  const Eigen::Vector3d mount_velocity = s.quad_velocity + s.quad_attitude * s.body_rates.cross(true_vehicle_.cable_mount);
  const Eigen::Vector3d d = s.payload_position - mount;
  e.cable_direction = d.normalized();
  // d/dt (d / |d|) = (d_dot - rho (rho . d_dot)) / |d|
  const Eigen::Vector3d d_dot = s.payload_velocity - mount_velocity;
  e.cable_direction_rate = (d_dot - e.cable_direction * e.cable_direction.dot(d_dot)) / d.norm();
  return e;
}

StepOutput Simulator::step() {
  if (!mass_added_ && time() + 0.5 * params_.step >= params_.added_mass_time) {
    physics_.set_payload_mass(true_vehicle_.payload_mass + params_.added_mass);
    mass_added_ = true;
  }
  StepOutput out;
  // Sensors sample the state at the start of the step (time()).
  const StateEstimate exact = truth();
  const Eigen::Matrix3d rotation = exact.quad_attitude.toRotationMatrix();
  // Half a step of tolerance: the times are given in seconds, the steps are counted.
  const double t = time() + 0.5 * params_.step;
  if (due(params_.imu.rate_hz)) {
    out.imu = imu_.sample(exact.body_rates, rotation.transpose() * (exact.quad_acceleration + true_vehicle_.gravity * kUp));
    if (params_.imu_dropout.covers(t)) out.imu.reset();
  }
  if (due(params_.cable_imu.rate_hz)) {
    const Eigen::Matrix3d frame = cable_frame(exact.cable_direction);
    // The cable turns at rho x rho_dot; it has no defined spin about itself.
    const Eigen::Vector3d cable_rate = exact.cable_direction.cross(exact.cable_direction_rate);
    out.cable_imu = cable_imu_.sample(frame.transpose() * cable_rate,
                                      frame.transpose() * (exact.payload_acceleration + true_vehicle_.gravity * kUp));
  }
  const Eigen::Vector4d delayed_speeds = rotor_delay_.push(physics_.state().rotor_speeds);
  if (due(params_.rotor_telemetry.rate_hz)) {
    Eigen::Vector4d measured = delayed_speeds;
    for (int i = 0; i < 4; ++i) measured(i) = std::max(0.0, measured(i) + params_.rotor_telemetry.noise * normal_(random_));
    if (!params_.rotor_speeds_dropout.covers(t)) out.rotor_speeds = measured;
  }
  {
    MocapReading frame;
    frame.stamp = exact.stamp;
    auto noise = [&](double sigma) { return Eigen::Vector3d(sigma * normal_(random_), sigma * normal_(random_), sigma * normal_(random_)); };
    const MocapNoise& m = params_.mocap;
    frame.quad_position = exact.quad_position + noise(m.position_noise);
    frame.payload_position = exact.payload_position + noise(m.position_noise);
    frame.quad_attitude = exact.quad_attitude;
    const Eigen::Vector3d tilt = noise(m.attitude_noise);
    if (tilt.norm() > 0) frame.quad_attitude = frame.quad_attitude * Eigen::Quaterniond(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()));
    const MocapReading delayed = mocap_delay_.push(frame);
    const MocapFaults& f = params_.mocap_faults;
    if (due(m.rate_hz) && !f.dropout.covers(t)) {
      out.mocap = delayed;
      if (!outlier_done_ && !f.outlier_jump.isZero(0) && t >= f.outlier_time) {
        out.mocap->quad_position += f.outlier_jump;
        outlier_done_ = true;
      }
    }
  }
  wind_velocity_ = wind_.step(params_.step);
  physics_.set_external_forces(Eigen::Vector3d::Zero(),
                               params_.push_window.covers(t) ? params_.push_force : Eigen::Vector3d::Zero());
  out.physics = physics_.step(params_.step, command_, wind_velocity_);
  ++steps_;
  return out;
}

}  // namespace autotrans::sim
