// Our G1/G2 against the simulator's rotor model (written independently), and the
// structure the allocator relies on.
#include "autotrans/indi/propeller_model.hpp"

#include <gtest/gtest.h>

#include <random>

#include "autotrans/sim/rotor_model.hpp"
#include "test_vehicle.hpp"

using namespace autotrans::indi;

TEST(PropellerModel, MatchesTheSimulatorRotorModel) {
  const autotrans::vehicle::Vehicle vehicle = test_support::nominal_vehicle();
  const PropellerModel ours(test_support::propeller_of(vehicle));
  const autotrans::sim::RotorModel simulator(vehicle.rotor);
  EXPECT_NEAR((ours.g1() - simulator.g1()).norm(), 0.0, 1e-12 * simulator.g1().norm());
  EXPECT_NEAR((ours.g2() - simulator.g2()).norm(), 0.0, 1e-12 * simulator.g2().norm());
  EXPECT_EQ(ours.spin(), simulator.spin());
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> speed(vehicle.rotor.min_speed, vehicle.rotor.max_speed), acceleration(-5e4, 5e4);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector4d n(speed(random), speed(random), speed(random), speed(random));
    const Eigen::Vector4d n_dot(acceleration(random), acceleration(random), acceleration(random), acceleration(random));
    const Eigen::Vector4d expected = simulator.wrench(n, n_dot);
    EXPECT_NEAR((ours.wrench(n, n_dot) - expected).norm(), 0.0, 1e-12 * expected.norm());
    EXPECT_NEAR(ours.collective_thrust(n), expected(0) - 0.0, 1e-12 * expected(0));
  }
}

TEST(PropellerModel, SpinSpansTheNullSpaceOfThrustRollPitch) {
  const PropellerModel model(test_support::propeller_of(test_support::nominal_vehicle()));
  EXPECT_NEAR((model.g1().topRows<3>() * model.spin()).norm(), 0.0, 1e-15);
  // the yaw row is not orthogonal to it: moving along s changes yaw by -4 k_m per unit
  EXPECT_NEAR(model.g1().row(3).dot(model.spin()), -4 * model.params().drag_coefficient, 1e-20);
  EXPECT_NEAR((model.g1() * model.g1_inverse() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-12);
}

TEST(PropellerModel, SpeedingUpTheFrontRightRotorRollsLeftPitchesBackAndYawsClockwise) {
  const PropellerModel model(test_support::propeller_of(test_support::nominal_vehicle()));
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(2000.0);
  Eigen::Vector4d faster = hover;
  faster(0) += 100.0;
  const Eigen::Vector4d delta = model.wrench(faster, Eigen::Vector4d::Zero()) - model.wrench(hover, Eigen::Vector4d::Zero());
  const PropellerParams& p = model.params();
  const double lift = p.thrust_coefficient * (2100.0 * 2100.0 - 2000.0 * 2000.0);
  EXPECT_NEAR(delta(0), lift, 1e-12);
  EXPECT_NEAR(delta(1), -p.arm_length * std::sin(p.arm_angle) * lift, 1e-12);  // right side up: -x torque
  EXPECT_NEAR(delta(2), -p.arm_length * std::cos(p.arm_angle) * lift, 1e-12);  // nose up: -y torque
  EXPECT_LT(delta(3), 0.0);                                                    // CCW rotor: clockwise reaction
}
