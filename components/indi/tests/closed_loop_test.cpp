// The rate loops flying the simulator (autotrans_sim, config/vehicle.yaml and
// config/sim.yaml: sensor noise and latency, and the true cable mount 1 cm, -0.5 cm,
// -3 cm off the centre of mass, which the controllers do not know). The cable
// tension through the offset mount is an unknown torque of about
// (0.014, 0.028, 0) N m at hover.
#include <gtest/gtest.h>

#include <functional>

#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/indi/rate_pid.hpp"
#include "autotrans/sim/simulator.hpp"
#include "test_vehicle.hpp"

using namespace autotrans::indi;

namespace {

autotrans::sim::SimParams sim_params() {
  autotrans::runtime::Params params(autotrans::sim::sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return autotrans::sim::sim_from(params);
}

// Rotor speed commands from (command, gyro, latest measured rotor speeds).
using Loop = std::function<Eigen::Vector4d(const RateCommand&, const Eigen::Vector3d&, const Eigen::Vector4d&)>;

struct StepResponse {
  double steady_error = 0;    // mean |omega_r - omega| over the last 0.5 s, rad/s
  double rise_time = 0;       // s until the yaw rate first reaches 90 % of the step
  double max_tilt = 0;        // rad
};

// Hover, then at 0.3 s a yaw-rate step to 1 rad/s with roll and pitch rates held at
// zero; the collective is the nominal hover thrust throughout. Runs `end` s.
StepResponse fly_yaw_step(const Loop& loop, double end = 1.5) {
  const autotrans::vehicle::Vehicle vehicle = test_support::nominal_vehicle();
  autotrans::sim::Simulator simulator(vehicle, sim_params());
  simulator.reset(Eigen::Vector3d(0, 0, 2), 0.0);
  const double step_time = 0.3, window = 0.5;
  Eigen::Vector4d speeds = simulator.physics().state().rotor_speeds;
  RateCommand command;
  command.collective_thrust = (vehicle.quad_mass + vehicle.payload_mass) * vehicle.gravity;
  StepResponse response;
  response.rise_time = -1;
  int samples = 0;
  while (simulator.time() < end) {
    const double t = simulator.time();
    command.body_rates = t >= step_time ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d::Zero();
    const autotrans::sim::StepOutput out = simulator.step();
    if (out.rotor_speeds) speeds = *out.rotor_speeds;
    if (out.imu) simulator.set_rotor_command(loop(command, out.imu->angular_velocity, speeds));
    const autotrans::sim::PhysicsState& s = simulator.physics().state();
    if (response.rise_time < 0 && s.body_rates.z() >= 0.9) response.rise_time = simulator.time() - step_time;
    const Eigen::Vector3d up = s.quad_attitude * Eigen::Vector3d::UnitZ();
    response.max_tilt = std::max(response.max_tilt, std::acos(std::min(1.0, up.z())));
    if (simulator.time() > end - window) {
      response.steady_error += (command.body_rates - s.body_rates).norm();
      ++samples;
    }
  }
  response.steady_error /= samples;
  return response;
}

}  // namespace

// The PID of the given gains on the nominal vehicle, 500 Hz.
RatePid rate_pid(const RatePidGains& gains) {
  RatePidParams params;
  params.loop = test_support::rate_loop_of(test_support::nominal_vehicle());
  params.gains = gains;
  return RatePid(params);
}

TEST(ClosedLoop, IndiRejectsTheUnknownMountTorqueAProportionalLoopCannot) {
  const autotrans::vehicle::Vehicle vehicle = test_support::nominal_vehicle();
  IndiController indi(test_support::indi_params_of(vehicle));
  RatePid proportional = rate_pid(RatePidGains{});  // K_p 20/s, no I, D or FF

  const StepResponse with_indi = fly_yaw_step([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d& n) {
    return indi.update(c, gyro, n).allocation.rotor_speeds;
  });
  const StepResponse with_p = fly_yaw_step([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d&) {
    return proportional.update(c, gyro).allocation.rotor_speeds;
  });
  std::printf("steady rate error: INDI %.4f rad/s, P only %.4f rad/s; yaw rise time INDI %.3f s, P only %.3f s; "
              "max tilt INDI %.3f rad, P only %.3f rad\n",
              with_indi.steady_error, with_p.steady_error, with_indi.rise_time, with_p.rise_time,
              with_indi.max_tilt, with_p.max_tilt);
  // The proportional loop's error is about J^-1 d / K for the mount torque d.
  EXPECT_GT(with_p.steady_error, 0.2);
  EXPECT_LT(with_indi.steady_error, 0.05);
  EXPECT_LT(with_indi.steady_error, 0.1 * with_p.steady_error);
  EXPECT_GT(with_indi.rise_time, 0.0);
  EXPECT_LT(with_indi.rise_time, 0.4);
  EXPECT_LT(with_indi.max_tilt, 0.05);
}

// The integrator of the baseline PID cancels the same steady torque: what the
// AutoTrans vehicle's ArduPilot rate loop does without INDI.
TEST(ClosedLoop, ThePidsIntegratorCancelsTheUnknownMountTorque) {
  RatePidGains gains;
  gains.i = Eigen::Vector3d(60, 60, 60);
  RatePid pid = rate_pid(gains);
  RatePid proportional = rate_pid(RatePidGains{});
  // 3 s: the integrator's zero at K_i / K_p = 3/s settles in about 1 s.
  const StepResponse with_pid = fly_yaw_step([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d&) {
    return pid.update(c, gyro).allocation.rotor_speeds;
  }, 3.0);
  const StepResponse with_p = fly_yaw_step([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d&) {
    return proportional.update(c, gyro).allocation.rotor_speeds;
  }, 3.0);
  std::printf("steady rate error: PI (K_i 60/s^2) %.4f rad/s, P only %.4f rad/s; max tilt %.3f / %.3f rad; "
              "integrator (%.2f, %.2f, %.2f) rad/s^2\n",
              with_pid.steady_error, with_p.steady_error, with_pid.max_tilt, with_p.max_tilt, pid.integrator().x(),
              pid.integrator().y(), pid.integrator().z());
  EXPECT_LT(with_pid.steady_error, 0.25 * with_p.steady_error);
  EXPECT_LT(with_pid.max_tilt, with_p.max_tilt);
  // The mount torque (0.014, 0.028, 0) N m at hover needs J^-1 d = (5.3, 10.6, 0) rad/s^2
  // from the integrator, which the roll and pitch integrators approach (with sign).
  EXPECT_GT(pid.integrator().head<2>().norm(), 5.0);
}
