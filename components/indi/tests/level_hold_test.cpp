// The failsafe of level_hold.hpp flown in-process on autotrans_sim (config/sim.yaml:
// sensor noise, the unknown cable mount) through INDI at 500 Hz: levelling from a
// tilt, holding the height with and without an unknown weight, and the descent on the
// gyro and accelerometer alone.
#include "autotrans/indi/level_hold.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "autotrans/indi/indi_controller.hpp"
#include "manoeuvre.hpp"

using namespace autotrans;
using namespace autotrans::indi;

namespace {

LevelHoldParams params_of(const vehicle::Vehicle& v) {
  LevelHoldParams p;
  p.mass = v.quad_mass + v.payload_mass;
  p.gravity = v.gravity;
  return p;
}

double tilt_of(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

struct Flight {
  double tilt_after_1s = 0;    // largest tilt from 1 s after the failsafe began, rad
  double max_height_error = 0; // largest |z - z at the start of the failsafe|, m
  double final_height_error = 0;  // |z - z_0| at the end, m
  double mean_climb_rate = 0;  // mean quadrotor v_z over the second half of the failsafe, m/s
  double peak_horizontal_speed = 0;   // largest quadrotor |v_xy| over the failsafe's first 0.5 s, m/s
  double horizontal_speed_at_3s = 0;  // quadrotor |v_xy| 3 s after the failsafe began, m/s
  double tilt_after_4s = 0;    // largest tilt from 4 s after the failsafe began (braking is over), rad
  bool finite = true;
};

enum class Mode { kHold, kDescend };

// Hover at 3 m (payload), then `upset` s of a 2 rad/s roll and 1 rad/s pitch command
// (the NMPC's last command gone wrong), then `duration` s of the failsafe in `mode`:
// holding on the true state, or descending on the simulator's IMU.
Flight fly(Mode mode, double upset, double duration, double added_mass = 0,
           double brake_gain = LevelHoldParams{}.brake_gain) {
  const vehicle::Vehicle vehicle = test_support::nominal_vehicle();
  sim::SimParams sim_params = test_support::sim_params_from_config();
  sim_params.added_mass = added_mass;
  sim_params.added_mass_time = 0.5 + upset;
  sim::Simulator simulator(vehicle, sim_params);
  simulator.reset(Eigen::Vector3d(0, 0, 3), 0.0);
  IndiController indi(test_support::indi_params_of(vehicle, {20.0, 500.0}));
  LevelHoldParams failsafe_params = params_of(vehicle);
  failsafe_params.brake_gain = brake_gain;
  LevelHold failsafe(failsafe_params);
  const double dt = 1.0 / sim_params.imu.rate_hz, hover = (vehicle.quad_mass + vehicle.payload_mass) * vehicle.gravity;
  const double start = 0.5 + upset, end = start + duration;
  Eigen::Vector4d speeds = simulator.physics().state().rotor_speeds;
  double start_height = 0, climb_sum = 0;
  int climb_samples = 0;
  Flight flight;
  while (simulator.time() < end) {
    const double t = simulator.time();
    const sim::StepOutput out = simulator.step();
    if (out.rotor_speeds) speeds = *out.rotor_speeds;
    const sim::PhysicsState& s = simulator.physics().state();
    if (!s.quad_position.allFinite()) {
      flight.finite = false;
      break;
    }
    if (out.imu) {
      RateCommand command;
      command.collective_thrust = hover;
      if (t >= 0.5 && t < start) command.body_rates = Eigen::Vector3d(2.0, 1.0, 0.0);
      if (t >= start) {
        if (mode == Mode::kHold || t < start + dt) {
          // The first failsafe cycle of a descent still has a state: the one it starts from.
          command = failsafe.hold(s.quad_attitude, s.quad_position.z(), s.quad_velocity, dt);
        } else {
          command = failsafe.descend(out.imu->angular_velocity, out.imu->linear_acceleration, dt);
        }
      }
      simulator.set_rotor_command(indi.update(command, out.imu->angular_velocity, speeds).allocation.rotor_speeds);
    }
    if (t < start) {
      start_height = s.quad_position.z();
      continue;
    }
    if (t >= start + 1.0) flight.tilt_after_1s = std::max(flight.tilt_after_1s, tilt_of(s.quad_attitude));
    if (t >= start + 4.0) flight.tilt_after_4s = std::max(flight.tilt_after_4s, tilt_of(s.quad_attitude));
    const double horizontal_speed = s.quad_velocity.head<2>().norm();
    if (t <= start + 0.5) flight.peak_horizontal_speed = std::max(flight.peak_horizontal_speed, horizontal_speed);
    if (t <= start + 3.0) flight.horizontal_speed_at_3s = horizontal_speed;
    flight.max_height_error = std::max(flight.max_height_error, std::abs(s.quad_position.z() - start_height));
    flight.final_height_error = std::abs(s.quad_position.z() - start_height);
    if (t >= start + duration / 2) {
      climb_sum += s.quad_velocity.z();
      ++climb_samples;
    }
  }
  if (climb_samples > 0) flight.mean_climb_rate = climb_sum / climb_samples;
  std::printf("failsafe %s for %.1f s (+%.0f g, k_brake %.1f/s): tilt after 1 s <= %.2f deg (after 4 s %.2f), "
              "height error <= %.3f m, "
              "%.3f m at the end, mean v_z over the second half %.3f m/s, horizontal speed %.3f m/s at most in the first "
              "0.5 s, %.3f m/s after 3 s\n",
              mode == Mode::kHold ? "holding" : "descending", duration, 1000 * added_mass, brake_gain,
              flight.tilt_after_1s * 180 / M_PI, flight.tilt_after_4s * 180 / M_PI, flight.max_height_error, flight.final_height_error,
              flight.mean_climb_rate, flight.peak_horizontal_speed, flight.horizontal_speed_at_3s);
  return flight;
}

// The upset leaves the vehicle tilted 32 degrees and sets the payload swinging by up to
// 43 degrees, which the failsafe does not damp (it levels; it does not hold position):
// through the offset cable mount the swing keeps tilting the vehicle by a few degrees.
constexpr double kLevelAfter1s = 7.0 * M_PI / 180;

TEST(LevelHold, LevelsFromATiltWithinOneSecondAndHoldsTheHeight) {
  const Flight flight = fly(Mode::kHold, 0.3, 5.0);
  ASSERT_TRUE(flight.finite);
  EXPECT_LT(flight.tilt_after_1s, kLevelAfter1s) << "tilt after 1 s: " << flight.tilt_after_1s * 180 / M_PI << " deg";
  EXPECT_LT(flight.max_height_error, 0.15) << flight.max_height_error;
  EXPECT_LT(flight.final_height_error, 0.03) << flight.final_height_error;
}

TEST(LevelHold, TakesUpAnUnknownWeightWithItsIntegral) {
  // 200 g hooked onto the payload as the failsafe begins: 14 % more weight than it assumes.
  const Flight flight = fly(Mode::kHold, 0.3, 8.0, 0.2);
  ASSERT_TRUE(flight.finite);
  EXPECT_LT(flight.tilt_after_1s, kLevelAfter1s);
  EXPECT_LT(flight.max_height_error, 0.4) << flight.max_height_error;
  EXPECT_LT(flight.final_height_error, 0.05) << flight.final_height_error;
}

TEST(LevelHold, DescendsAtItsStatedSpeedOnTheImuAlone) {
  // 1 s of holding v_z = 0 (descent_delay), then the descent: the second half is 2.5-5 s.
  // It brakes for its first 3 s (BrakesOnTheIntegratedVelocityWithoutState), then levels.
  const Flight flight = fly(Mode::kDescend, 0.3, 5.0);
  ASSERT_TRUE(flight.finite);
  EXPECT_LT(flight.tilt_after_4s, kLevelAfter1s) << "tilt after 4 s: " << flight.tilt_after_4s * 180 / M_PI << " deg";
  // 0.5 m/s stated; the accelerometer's bias and the gyro's drift are all it loses.
  EXPECT_NEAR(flight.mean_climb_rate, -0.5, 0.1) << flight.mean_climb_rate;
}

TEST(LevelHold, BrakesOnTheIntegratedVelocityWithoutState) {
  // The upset leaves the vehicle moving sideways; without state the descent brakes on
  // the velocity integrated from the accelerometer since the last state. Without the
  // brake (k_brake 0) it coasts on, slowed only by drag.
  const Flight braking = fly(Mode::kDescend, 0.3, 5.0);
  const Flight coasting = fly(Mode::kDescend, 0.3, 5.0, 0.0, 0.0);
  ASSERT_TRUE(braking.finite && coasting.finite);
  ASSERT_GT(braking.peak_horizontal_speed, 1.0);  // the upset's sideways speed
  EXPECT_LT(braking.horizontal_speed_at_3s, 0.15 * braking.peak_horizontal_speed) << braking.horizontal_speed_at_3s;
  EXPECT_GT(coasting.horizontal_speed_at_3s, 0.5 * coasting.peak_horizontal_speed) << coasting.horizontal_speed_at_3s;
  EXPECT_NEAR(braking.mean_climb_rate, -0.5, 0.1) << braking.mean_climb_rate;
}

TEST(LevelHold, BrakingTiltsTowardsTheDecelerationWithinItsBound) {
  LevelHoldParams p;
  p.mass = 1.0;
  p.descent_delay = 10;
  LevelHold failsafe(p);
  // Level and moving at 3 m/s along +x: the brake asks for -min(k_brake 3, 2) m/s^2 along
  // x, so z_d = (-2, 0, g) / |.| and the rate turns the body about +y by -(pitch towards -x).
  failsafe.hold(Eigen::Quaterniond::Identity(), 1.0, Eigen::Vector3d(3, 0, 0), 0.002);
  const RateCommand c = failsafe.descend(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, p.gravity), 0.002);
  const Eigen::Vector3d direction = Eigen::Vector3d(-p.max_brake_acceleration, 0, p.gravity).normalized();
  const Eigen::Vector3d expected = p.level_gain * Eigen::Vector3d::UnitZ().cross(direction);
  EXPECT_NEAR(c.body_rates.x(), expected.x(), 1e-12);
  EXPECT_NEAR(c.body_rates.y(), expected.y(), 1e-12);
  EXPECT_LT(c.body_rates.y(), 0.0);
  EXPECT_NEAR(c.body_rates.z(), 0.0, 1e-12);
  // After brake_duration without state it only levels: the integration has drifted.
  RateCommand later;
  for (int i = 0; i < 1600; ++i) later = failsafe.descend(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, p.gravity), 0.002);
  EXPECT_NEAR(later.body_rates.norm(), 0.0, 1e-12);
  // The bridge's form (attitude and v_z from a flight controller) never brakes.
  LevelHold bridge(p);
  const RateCommand b = bridge.descend(Eigen::Quaterniond::Identity(), 0.0, 0.002);
  EXPECT_NEAR(b.body_rates.norm(), 0.0, 1e-12);
}

TEST(LevelHold, LevelRatesTurnTheBodyAxisUpAndNeverTheHeading) {
  LevelHoldParams p;
  p.mass = 1.433;
  LevelHold failsafe(p);
  // Rolled +0.2 rad about body x, yawed 1 rad: the rate is -k_level sin(0.2) about x.
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const RateCommand c = failsafe.hold(q, 2.0, Eigen::Vector3d::Zero(), 0.002);
  EXPECT_NEAR(c.body_rates.x(), -p.level_gain * std::sin(0.2), 1e-12);
  EXPECT_NEAR(c.body_rates.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.body_rates.z(), 0.0, 1e-12);
  // At its own height and at rest: the weight, tilt-compensated.
  EXPECT_NEAR(c.collective_thrust, p.mass * p.gravity / std::cos(0.2), 1e-9);
  EXPECT_DOUBLE_EQ(failsafe.hold_height(), 2.0);
}

TEST(LevelHold, DescendPropagatesTheAttitudeAndTheVerticalVelocity) {
  LevelHoldParams p;
  p.mass = 1.0;
  p.descent_delay = 1.5;
  LevelHold failsafe(p);
  failsafe.hold(Eigen::Quaterniond::Identity(), 0.0, Eigen::Vector3d::Zero(), 0.01);
  // 0.1 rad/s about x for 1 s in 100 steps, and a specific force of g + 1 along body z:
  // 0.1 rad of roll and (nearly) 1 m/s of climb. Within descent_delay the reference
  // speed is 0, after it -descent_speed.
  RateCommand c;
  for (int i = 0; i < 100; ++i) c = failsafe.descend(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0, p.gravity + 1.0), 0.01);
  EXPECT_NEAR(Eigen::AngleAxisd(failsafe.attitude()).angle(), 0.1, 1e-12);
  // (R f)_z = (g + 1) cos(roll), integrated with roll(t) = 0.1 t at the step ends.
  double expected = 0;
  for (int i = 1; i <= 100; ++i) expected += ((p.gravity + 1.0) * std::cos(0.001 * i) - p.gravity) * 0.01;
  EXPECT_NEAR(failsafe.vertical_velocity(), expected, 1e-12);
  EXPECT_FALSE(failsafe.holding());
  const double cos_roll = std::cos(0.1);
  EXPECT_NEAR(c.collective_thrust, p.mass * (p.gravity + p.velocity_gain * (0.0 - expected)) / cos_roll, 1e-9);
  for (int i = 0; i < 60; ++i) c = failsafe.descend(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, p.gravity), 0.01);
  const double v = failsafe.vertical_velocity();
  EXPECT_NEAR(c.collective_thrust, p.mass * (p.gravity + p.velocity_gain * (-p.descent_speed - v)) / cos_roll, 1e-9);
}

TEST(LevelHold, RejectsBadParametersNamingTheField) {
  LevelHoldParams p;
  p.mass = 1.0;
  p.descent_speed = 0;
  try {
    LevelHold failsafe(p);
    FAIL() << "accepted descent_speed 0";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("descent_speed"), std::string::npos) << error.what();
  }
  p.descent_speed = 0.5;
  p.mass = std::nan("");
  EXPECT_THROW(LevelHold{p}, std::invalid_argument);
}

}  // namespace
