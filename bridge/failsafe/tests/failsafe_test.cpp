// The bridge's failsafe flown in-process on autotrans_sim (config/vehicle.yaml and
// config/sim.yaml, the cable mount offset included) from an upset: it levels and sinks at
// its descent speed, on the simulator's attitude, body rates and vertical velocity.
#include "autotrans/bridge/failsafe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/runtime/params.hpp"
#include "autotrans/sim/simulator.hpp"
#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans;

namespace {

bridge::FailsafeParams params_of(const vehicle::Vehicle& v, double rate_hz) {
  bridge::FailsafeParams p;
  p.level.mass = v.quad_mass + v.payload_mass;
  p.level.gravity = v.gravity;
  p.level.descent_delay = 0;
  p.rate_pid.loop = control_config::rate_loop_of(v);
  p.rate_pid.sample_rate_hz = rate_hz;
  p.rate_pid.gains.p = Eigen::Vector3d(30, 30, 5);
  p.rate_pid.gains.i = Eigen::Vector3d(150, 150, 10);
  return p;
}

TEST(BridgeFailsafe, LevelsFromAnUpsetAndSinksAtItsDescentSpeed) {
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
  runtime::Params sim_config(sim::sim_schema());
  sim_config.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  const sim::SimParams sim_params = sim::sim_from(sim_config);
  sim::Simulator simulator(vehicle, sim_params);
  simulator.reset(Eigen::Vector3d(0, 0, 4), 0.0);
  bridge::Failsafe failsafe(params_of(vehicle, 1.0 / sim_params.step));
  // The upset: 0.1 s of rotors 0 and 3 faster than 1 and 2 (a roll and pitch torque).
  const Eigen::Vector4d hover = simulator.physics().state().rotor_speeds;
  simulator.set_rotor_command(hover.cwiseProduct(Eigen::Vector4d(1.04, 0.96, 0.96, 1.04)));
  while (simulator.time() < 0.1) simulator.step();
  const double start = simulator.time();
  double tilt_at_start = 0, tilt_after_1s = 0, sink_sum = 0;
  int sink_samples = 0;
  auto tilt_of = [](const Eigen::Quaterniond& q) {
    return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
  };
  while (simulator.time() < start + 4.0) {
    const sim::PhysicsState& s = simulator.physics().state();
    if (simulator.time() == start) tilt_at_start = tilt_of(s.quad_attitude);
    simulator.set_rotor_command(failsafe.update(s.quad_attitude, s.body_rates, s.quad_velocity.z()));
    simulator.step();
    const double t = simulator.time() - start;
    if (t >= 1.0) tilt_after_1s = std::max(tilt_after_1s, tilt_of(simulator.physics().state().quad_attitude));
    if (t >= 1.5) {
      sink_sum += simulator.physics().state().quad_velocity.z();
      ++sink_samples;
    }
    ASSERT_TRUE(simulator.physics().state().quad_position.allFinite());
  }
  const double sink = sink_sum / sink_samples;
  std::printf("bridge failsafe: tilt %.1f deg at its start, <= %.2f deg from 1 s on; v_z %.3f m/s over 1.5-4 s\n",
              tilt_at_start * 180 / M_PI, tilt_after_1s * 180 / M_PI, sink);
  EXPECT_GT(tilt_at_start, 10.0 * M_PI / 180);  // the upset was one
  EXPECT_LT(tilt_after_1s, 5.0 * M_PI / 180);
  EXPECT_NEAR(sink, -0.5, 0.05);
}

TEST(BridgeFailsafe, RejectsANonPositiveAgeLimit) {
  bridge::FailsafeParams p;
  p.level.mass = 1.0;
  p.rate_pid.loop = control_config::rate_loop_of(
      vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml"));
  p.motor_command_max_age_s = 0;
  try {
    bridge::Failsafe failsafe(p);
    FAIL() << "accepted an age limit of 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("motor_command_max_age_s"), std::string::npos);
  }
}

}  // namespace
