// "Load-and-fly" (AutoTrans section VI.B): 0.05 kg hooked onto the payload in
// flight. The simulator (config/vehicle.yaml + config/sim.yaml: sensor noise and
// latency, drag, offset cable mount) hovers under the INDI rate loop with a level
// attitude loop and an altitude PD in this test; the force estimator reads the
// estimated state (the state estimator on motion capture with its 4 ms latency and
// both IMUs, as in flight: no exact value reaches it) and rotor telemetry at 100 Hz.
// The combined external force along z must go from about 0 to -0.05 g = -0.49 N.
#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/estimator/external_force_estimator.hpp"
#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/state_estimator/state_estimator.hpp"
#include "synthetic.hpp"

using namespace autotrans;

namespace {

sim::SimParams sim_params() {
  runtime::Params params(sim::sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return sim::sim_from(params);
}

}  // namespace

TEST(LoadAndFly, CombinedForceAlongZSettlesAtTheAddedWeight) {
  const vehicle::Vehicle vehicle = estimator::test_support::nominal_vehicle();
  sim::SimParams params = sim_params();
  const double added_mass = 0.05, added_at = 2.0, end = 5.0;
  params.added_mass = added_mass;
  params.added_mass_time = added_at;
  sim::Simulator simulator(vehicle, params);
  simulator.reset(Eigen::Vector3d(0, 0, 2), 0.0);

  const estimator::ExternalForceEstimatorParams estimator_params = estimator::test_support::estimator_params(vehicle);
  estimator::ExternalForceEstimator force_estimator(estimator_params);
  indi::IndiParams indi_params;
  indi_params.loop.inertia = vehicle.inertia;
  indi_params.loop.propeller = estimator_params.propeller;
  indi::IndiController rate_loop(indi_params);

  const double total_mass = vehicle.quad_mass + vehicle.payload_mass, g = vehicle.gravity;
  const double hover_height = simulator.physics().state().quad_position.z();
  Eigen::Vector4d rotor_speeds = simulator.physics().state().rotor_speeds;
  state_estimator::StateEstimatorParams state_params;
  state_params.cable_mount = vehicle.cable_mount;
  state_params.cable_length = vehicle.cable_length;
  state_params.gravity = vehicle.gravity;
  state_estimator::StateEstimator state_estimator(state_params);
  std::optional<state_estimator::VehicleStateEstimate> state;
  const double expected = -added_mass * g;
  double before_sum = 0, after_sum = 0, settle_time = -1;
  int before_count = 0, after_count = 0;
  while (simulator.time() < end) {
    const double measured_at = simulator.time();
    const sim::StepOutput out = simulator.step();
    if (out.rotor_speeds) rotor_speeds = *out.rotor_speeds;
    if (out.imu) state_estimator.add_imu({measured_at, out.imu->angular_velocity, out.imu->linear_acceleration});
    if (out.cable_imu)
      state_estimator.add_cable_imu({measured_at, out.cable_imu->angular_velocity, out.cable_imu->linear_acceleration});
    if (out.mocap)
      state_estimator.add_mocap({out.mocap->stamp, out.mocap->quad_position, out.mocap->quad_attitude,
                                 out.mocap->payload_position});
    const double t = simulator.time();
    if (state_estimator.healthy(t)) state = state_estimator.latest();
    if (out.imu) {
      // level attitude (small-angle quaternion error) and altitude PD on the truth
      const sim::PhysicsState& s = simulator.physics().state();
      Eigen::Quaterniond error = s.quad_attitude;
      if (error.w() < 0) error.coeffs() *= -1;
      indi::RateCommand command;
      command.body_rates = -2.0 * 6.0 * error.vec();
      const double vertical = -4.0 * (s.quad_position.z() - hover_height) - 3.0 * s.quad_velocity.z();
      command.collective_thrust = total_mass * (g + vertical) / std::max(0.5, (s.quad_attitude * Eigen::Vector3d::UnitZ()).z());
      simulator.set_rotor_command(rate_loop.update(command, out.imu->angular_velocity, rotor_speeds).allocation.rotor_speeds);
    }
    if (simulator.steps() % 10 == 0 && state) {  // 100 Hz
      estimator::ForceSample sample;
      sample.quad_acceleration = state->quad_acceleration;
      sample.payload_acceleration = state->payload_acceleration;
      sample.cable_direction = state->cable_direction;
      sample.attitude = state->quad_attitude;
      sample.rotor_speeds = rotor_speeds;
      const estimator::ExternalForces& f = force_estimator.update(sample);
      const double combined = f.quad.z() + f.payload.z();
      if (t > 1.0 && t <= added_at) {
        before_sum += combined;
        ++before_count;
      }
      if (t > added_at + 1.0) {
        after_sum += combined;
        ++after_count;
      }
      // settled: within 0.05 N of the added weight from here on
      const bool inside = std::abs(combined - expected) < 0.05;
      if (t > added_at && inside && settle_time < 0) settle_time = t - added_at;
      if (t > added_at && !inside) settle_time = -1;
    }
  }
  const double before = before_sum / before_count, after = after_sum / after_count;
  std::printf("combined external force z: %.4f N before, %.4f N after (expected %.4f), settled within 0.05 N after %.2f s\n",
              before, after, expected, settle_time);
  EXPECT_NEAR(before, 0.0, 0.05);
  EXPECT_NEAR(after, expected, 0.03);
  EXPECT_GT(settle_time, 0.0);
  EXPECT_LT(settle_time, 1.0);
}
