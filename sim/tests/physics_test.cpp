// Physical facts the simulator must reproduce, each with its number.
#include "autotrans/sim/physics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace autotrans::sim;
namespace vehicle = autotrans::vehicle;

namespace {

vehicle::Vehicle nominal_vehicle() {
  return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
}

constexpr double kDt = 0.001;
const Eigen::Vector3d kNoWind = Eigen::Vector3d::Zero();

}  // namespace

TEST(Physics, HoverAtAnalyticSpeedHoldsWithinOneCentimetre) {
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.reset_hanging({0, 0, 1}, 0.3, Eigen::Vector4d::Zero());
  // n = sqrt((m_Q + m_L) g / (4 k_f)) for every rotor.
  const double analytic = std::sqrt((v.quad_mass + v.payload_mass) * v.gravity / (4 * v.rotor.thrust_coefficient));
  const Eigen::Vector4d hover = physics.hover_rotor_speeds();
  EXPECT_NEAR(hover.minCoeff(), analytic, 1e-9);
  EXPECT_NEAR(hover.maxCoeff(), analytic, 1e-9);
  PhysicsState s = physics.state();
  s.rotor_speeds = hover;
  physics.set_state(s);
  const Eigen::Vector3d start_quad = s.quad_position, start_payload = s.payload_position;
  double max_deviation = 0;
  for (int k = 0; k < 2000; ++k) {
    physics.step(kDt, hover, kNoWind);
    max_deviation = std::max({max_deviation, (physics.state().quad_position - start_quad).norm(),
                              (physics.state().payload_position - start_payload).norm()});
  }
  EXPECT_LT(max_deviation, 0.01);
  EXPECT_LT(max_deviation, 1e-9) << "hover is an exact equilibrium of the model";
  EXPECT_NEAR(physics.tension(), v.payload_mass * v.gravity, 1e-9);
}

TEST(Physics, FreeFallWithRotorsOffAcceleratesBothBodiesAtMinusG) {
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.set_armed(false);
  physics.reset_hanging({0, 0, 10}, 0.0, Eigen::Vector4d::Zero());
  const double t = 1.0;
  for (int k = 0; k < 1000; ++k) physics.step(kDt, Eigen::Vector4d::Zero(), kNoWind);
  const double expected_drop = 0.5 * v.gravity * t * t;
  EXPECT_NEAR(physics.state().payload_position.z(), 10 - expected_drop, 1e-9);
  EXPECT_NEAR(physics.state().quad_velocity.z(), -v.gravity * t, 1e-9);
  EXPECT_NEAR(physics.state().payload_velocity.z(), -v.gravity * t, 1e-9);
  EXPECT_NEAR(physics.payload_acceleration().z(), -v.gravity, 1e-9);
  EXPECT_NEAR(physics.quad_acceleration().z(), -v.gravity, 1e-9);
}

TEST(Physics, ReleasedSwingConservesEnergyAndCableLength) {
  // Rotors off, drag off: gravity is the only force doing work, so the energy of the
  // swinging, tumbling system is conserved while it falls.
  vehicle::Vehicle v = nominal_vehicle();
  v.cable_mount = {0.02, -0.01, -0.03};  // an offset mount couples swing and rotation
  Physics physics(v, Aerodynamics{});
  physics.set_armed(false);
  physics.reset_hanging({0, 0, 50}, 0.0, Eigen::Vector4d::Zero());
  PhysicsState s = physics.state();
  // Swing: payload moving sideways, quadrotor spinning a little.
  s.payload_velocity = {1.5, 0.4, 0.0};
  s.quad_velocity = -s.payload_velocity * v.payload_mass / v.quad_mass;
  s.body_rates = {0.3, -0.2, 0.5};
  physics.set_state(s);
  // Put the state exactly on the constraint first (no velocity along the cable).
  physics.step(kDt, Eigen::Vector4d::Zero(), kNoWind);
  const double e0 = physics.energy();
  double max_length_error = 0, max_energy_error = 0;
  for (int k = 0; k < 2000; ++k) {
    physics.step(kDt, Eigen::Vector4d::Zero(), kNoWind);
    ASSERT_TRUE(physics.state().cable_taut) << "the cable stays taut while swinging in free fall, step " << k;
    max_length_error = std::max(max_length_error, std::abs(physics.cable_distance() - v.cable_length));
    max_energy_error = std::max(max_energy_error, std::abs(physics.energy() - e0));
  }
  EXPECT_LT(max_length_error, 1e-6);
  EXPECT_LT(max_energy_error / std::abs(e0), 1e-6) << "energy " << e0 << " J drifted by " << max_energy_error;
}

TEST(Physics, CableLengthStaysWithinOneMicrometreDuringManoeuvres) {
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.reset_hanging({0, 0, 1}, 0.0, Eigen::Vector4d::Zero());
  const Eigen::Vector4d hover = physics.hover_rotor_speeds();
  double max_error = 0, max_swing = 0;
  int taut_steps = 0;
  for (int k = 0; k < 3000; ++k) {
    // Roll/pitch oscillation plus a climb: the payload swings and the quadrotor tilts.
    const double phase = std::sin(2 * M_PI * k * kDt * 1.5);
    Eigen::Vector4d command = hover * 1.01;
    command(0) += 8 * phase;
    command(1) -= 8 * phase;
    command(2) += 4 * phase;
    command(3) -= 4 * phase;
    physics.step(kDt, command, kNoWind);
    if (physics.state().cable_taut) {
      ++taut_steps;
      max_error = std::max(max_error, std::abs(physics.cable_distance() - v.cable_length));
    }
    const Eigen::Vector3d rho = (physics.state().payload_position - physics.mount_position()).normalized();
    max_swing = std::max(max_swing, std::acos(std::min(1.0, -rho.z())));
  }
  EXPECT_EQ(taut_steps, 3000);
  EXPECT_GT(max_swing, 5 * M_PI / 180) << "the manoeuvre must really swing the payload";
  EXPECT_LT(max_error, 1e-6);
}

TEST(Physics, ThrownPayloadGoesSlackFliesBallisticallyAndRetightens) {
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.reset_hanging({0, 0, 1}, 0.0, Eigen::Vector4d::Zero());
  const Eigen::Vector4d hover = physics.hover_rotor_speeds();
  PhysicsState s = physics.state();
  s.rotor_speeds = hover;
  // The payload is tossed up at 1.5 m/s: the cable cannot push, so it must go slack.
  s.payload_velocity = {0, 0, 1.5};
  s.cable_taut = false;
  physics.set_state(s);
  // Thrust for the quadrotor alone keeps it still while the payload flies.
  const double quad_hover = std::sqrt(v.quad_mass * v.gravity / (4 * v.rotor.thrust_coefficient));
  const Eigen::Vector4d quad_only = Eigen::Vector4d::Constant(quad_hover);
  s.rotor_speeds = quad_only;
  physics.set_state(s);
  int slack_steps = 0;
  double max_ballistic_error = 0;
  bool retightened = false;
  for (int k = 1; k <= 1000 && !retightened; ++k) {
    const StepInfo info = physics.step(kDt, quad_only, kNoWind);
    if (info.retightened) {
      retightened = true;
      EXPECT_GT(info.impulse, 0);
      break;
    }
    ++slack_steps;
    const double t = k * kDt;
    max_ballistic_error =
        std::max(max_ballistic_error, std::abs(physics.state().payload_position.z() - (1 + 1.5 * t - 0.5 * v.gravity * t * t)));
  }
  ASSERT_TRUE(retightened);
  // Back at its starting height after 2 v / g.
  EXPECT_NEAR(slack_steps * kDt, 2 * 1.5 / v.gravity, 2 * kDt);
  EXPECT_LT(max_ballistic_error, 1e-9);
  EXPECT_TRUE(physics.state().cable_taut);
  // After the inelastic jerk the bodies move together along the cable.
  const Eigen::Vector3d rho = (physics.state().payload_position - physics.mount_position()).normalized();
  EXPECT_NEAR(rho.dot(physics.state().payload_velocity - physics.state().quad_velocity), 0, 1e-9);
  EXPECT_NEAR(physics.cable_distance(), v.cable_length, 1e-9);
}

TEST(Physics, QuadrotorDivingFasterThanGravitySlackensTheCable) {
  // The quadrotor moves down towards the hanging payload: holding them l apart
  // would take a pushing cable, so it goes slack.
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.reset_hanging({0, 0, 5}, 0.0, Eigen::Vector4d::Zero());
  PhysicsState s = physics.state();
  s.rotor_speeds = physics.hover_rotor_speeds();
  s.quad_velocity = {0, 0, -2.0};
  physics.set_state(s);
  physics.step(kDt, s.rotor_speeds, kNoWind);
  EXPECT_FALSE(physics.state().cable_taut);
  EXPECT_LT(physics.cable_distance(), v.cable_length);
}

TEST(Physics, SameInputsGiveBitIdenticalStates) {
  const vehicle::Vehicle v = nominal_vehicle();
  auto run = [&] {
    Physics physics(v, Aerodynamics{0.0, 0.05, 0.01, {0.1, 0.1, 0}});
    physics.reset_hanging({0, 0, 1}, 0.1, Eigen::Vector4d::Zero());
    for (int k = 0; k < 500; ++k)
      physics.step(kDt, physics.hover_rotor_speeds() * (1.0 + 0.01 * std::sin(k * 0.1)), Eigen::Vector3d(3, 1, 0));
    return physics.state();
  };
  const PhysicsState a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.quad_position.data(), b.quad_position.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(a.payload_velocity.data(), b.payload_velocity.data(), sizeof(double) * 3), 0);
}

// Rotor drag acts on the velocity through the air: a hovering vehicle in a 9 m/s
// wind is pushed by c_x 9 m/s (0.72 N at c_x = 0.08 N/(m/s)); one drifting with
// the wind feels none.
TEST(Physics, RotorDragActsOnTheAirspeedNotTheGroundSpeed) {
  const vehicle::Vehicle v = nominal_vehicle();
  const Aerodynamics rotor_drag_only{1.225, 0.0, 0.0, {0.08, 0.08, 0.0}};
  const Eigen::Vector3d wind(9, 0, 0);
  Physics hovering(v, rotor_drag_only);
  hovering.reset_hanging({0, 0, 1}, 0.0, Eigen::Vector4d::Zero());
  hovering.step(1e-5, hovering.hover_rotor_speeds(), wind);
  // The cable is vertical, so it takes none of the horizontal force at the first instant.
  EXPECT_NEAR(hovering.quad_acceleration().x(), 0.08 * 9 / v.quad_mass, 1e-9);
  EXPECT_NEAR(hovering.quad_acceleration().y(), 0.0, 1e-9);

  Physics drifting(v, rotor_drag_only);
  drifting.reset_hanging({0, 0, 1}, 0.0, Eigen::Vector4d::Zero());
  PhysicsState s = drifting.state();
  s.quad_velocity = s.payload_velocity = wind;
  s.rotor_speeds = drifting.hover_rotor_speeds();
  drifting.set_state(s);
  drifting.step(1e-5, s.rotor_speeds, wind);
  EXPECT_NEAR(drifting.quad_acceleration().x(), 0.0, 1e-9);
}

// The rotors' angular momentum h = J_p sum_i s_i n_i e_z turns with the body:
// rolling at w_x with h along z gives the pitch acceleration w_x h / J_yy
// (J w_dot = -w x h; w x J w is zero for a rate along a principal axis).
TEST(Physics, SpinningRotorsGiveTheGyroscopicMomentOfTheirAngularMomentum) {
  const vehicle::Vehicle v = nominal_vehicle();
  Physics physics(v, Aerodynamics{});
  physics.reset_hanging({0, 0, 1}, 0.0, Eigen::Vector4d::Zero());
  PhysicsState s = physics.state();
  // Counter-clockwise rotors (0, 1) faster, clockwise (2, 3) slower by the same
  // amount: no roll or pitch torque from thrust, a yaw torque only.
  const double hover = physics.hover_rotor_speeds()(0), delta = 100.0, roll_rate = 2.0;
  s.rotor_speeds << hover + delta, hover + delta, hover - delta, hover - delta;
  s.body_rates = Eigen::Vector3d(roll_rate, 0, 0);
  physics.set_state(s);
  const double dt = 1e-6;
  physics.step(dt, s.rotor_speeds, Eigen::Vector3d::Zero());
  const double momentum = v.rotor.rotor_inertia * 4 * delta;
  const double expected = roll_rate * momentum / v.inertia(1, 1);
  EXPECT_NEAR(physics.state().body_rates.y() / dt, expected, 1e-4 * expected);
  std::printf("gyroscopic pitch acceleration: %.4f rad/s^2 at w_x = %.1f rad/s, h = %.2e N m s\n",
              physics.state().body_rates.y() / dt, roll_rate, momentum);
}
