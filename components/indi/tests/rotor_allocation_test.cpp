// Exactness of the allocation within the limits and its priorities beyond them.
#include "autotrans/indi/rotor_allocation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_vehicle.hpp"

using namespace autotrans::indi;

namespace {

struct Fixture {
  PropellerModel model{test_support::propeller_of(test_support::nominal_vehicle())};
  RotorAllocator allocator{model};
  const PropellerParams& p = model.params();
  double hover_thrust() const { return 1.433 * 9.81; }
  // Some rotor at a speed limit.
  bool at_limit(const Eigen::Vector4d& n) const {
    return (n.array() - p.min_speed).abs().minCoeff() < 1e-6 || (n.array() - p.max_speed).abs().minCoeff() < 1e-6;
  }
};

}  // namespace

TEST(RotorAllocation, SteadyFormInvertsG1WithinTheLimits) {
  Fixture f;
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> speed(f.p.min_speed * 1.01, f.p.max_speed * 0.99);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector4d n(speed(random), speed(random), speed(random), speed(random));
    const Allocation a = f.allocator.allocate_steady(f.model.g1() * n.cwiseProduct(n));
    ASSERT_NEAR((a.rotor_speeds - n).cwiseAbs().maxCoeff() / n.minCoeff(), 0.0, 1e-9) << trial;
    EXPECT_FALSE(a.saturated());
  }
}

TEST(RotorAllocation, IndiFormSolvesTheRotorAccelerationTermExactly) {
  Fixture f;
  std::mt19937_64 random(12);
  std::uniform_real_distribution<double> speed(f.p.min_speed * 1.01, f.p.max_speed * 0.99), step(-300.0, 300.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector4d n(speed(random), speed(random), speed(random), speed(random));
    const Eigen::Vector4d current = n + Eigen::Vector4d(step(random), step(random), step(random), step(random));
    // w = G1 n^2 + G2 (n - n_f) / tau_m
    const Eigen::Vector4d wrench = f.model.wrench(n, (n - current) / f.p.time_constant);
    const Allocation a = f.allocator.allocate(wrench, current);
    ASSERT_NEAR((a.rotor_speeds - n).cwiseAbs().maxCoeff() / n.minCoeff(), 0.0, 1e-9) << trial;
    EXPECT_NEAR((a.wrench - wrench).norm(), 0.0, 1e-9 * wrench.norm());
  }
}

TEST(RotorAllocation, ExcessiveYawKeepsCollectiveRollAndPitch) {
  Fixture f;
  const Eigen::Vector4d current = Eigen::Vector4d::Constant(2075.0);
  for (double yaw : {-20.0, 20.0}) {
    const Eigen::Vector4d wrench(f.hover_thrust(), 0.01, -0.02, yaw);  // 20 N m: far beyond the rotors, even accelerating
    for (bool indi : {false, true}) {
      const Allocation a = indi ? f.allocator.allocate(wrench, current) : f.allocator.allocate_steady(wrench);
      EXPECT_NEAR(f.model.collective_thrust(a.rotor_speeds), wrench(0), 1e-9 * wrench(0));
      EXPECT_NEAR(a.wrench(0), wrench(0), 1e-9 * wrench(0));
      EXPECT_NEAR(a.wrench(1), wrench(1), 1e-9);
      EXPECT_NEAR(a.wrench(2), wrench(2), 1e-9);
      EXPECT_TRUE(a.yaw_limited);
      EXPECT_FALSE(a.thrust_limited);
      EXPECT_EQ(a.roll_pitch_scale, 1.0);
      EXPECT_GT(a.wrench(3) * yaw, 0.0) << "yaw keeps its sign";
      EXPECT_LT(std::abs(a.wrench(3)), std::abs(yaw));
      EXPECT_TRUE(f.at_limit(a.rotor_speeds)) << "the yaw reached is the largest the limits allow";
    }
  }
}

TEST(RotorAllocation, ExcessiveRollPitchIsScaledKeepingCollectiveAndDirection) {
  Fixture f;
  const Eigen::Vector4d wrench(f.hover_thrust(), 4.0, -3.0, 0.05);
  const Allocation a = f.allocator.allocate_steady(wrench);
  EXPECT_NEAR(a.wrench(0), wrench(0), 1e-9 * wrench(0));
  EXPECT_LT(a.roll_pitch_scale, 1.0);
  EXPECT_GT(a.roll_pitch_scale, 0.0);
  EXPECT_NEAR(a.wrench(1), a.roll_pitch_scale * wrench(1), 1e-9);
  EXPECT_NEAR(a.wrench(2), a.roll_pitch_scale * wrench(2), 1e-9);
  EXPECT_TRUE(f.at_limit(a.rotor_speeds));
  // Brute force along the null line u = p + lambda s: at 1.01 times the scale no
  // lambda keeps every rotor within its limits, at 0.99 times some lambda does.
  auto feasible = [&](double scale) {
    const double squared_min = f.p.min_speed * f.p.min_speed, squared_max = f.p.max_speed * f.p.max_speed;
    const Eigen::Vector4d p = f.model.g1_inverse() * Eigen::Vector4d(wrench(0), scale * wrench(1), scale * wrench(2), 0);
    for (int k = -200000; k <= 200000; ++k) {
      const Eigen::Vector4d u = p + (k * 1e-5 * squared_max) * f.model.spin();
      if (u.minCoeff() >= squared_min && u.maxCoeff() <= squared_max) return true;
    }
    return false;
  };
  EXPECT_FALSE(feasible(a.roll_pitch_scale * 1.01));
  EXPECT_TRUE(feasible(a.roll_pitch_scale * 0.99));
}

TEST(RotorAllocation, CollectiveBeyondTheRotorsIsClamped) {
  Fixture f;
  const double most = 4 * f.p.thrust_coefficient * f.p.max_speed * f.p.max_speed;
  const Allocation a = f.allocator.allocate_steady(Eigen::Vector4d(2 * most, 0, 0, 0));
  EXPECT_TRUE(a.thrust_limited);
  EXPECT_NEAR(a.wrench(0), most, 1e-9 * most);
  EXPECT_NEAR((a.rotor_speeds.array() - f.p.max_speed).abs().maxCoeff(), 0.0, 1e-9);
  const Allocation low = f.allocator.allocate_steady(Eigen::Vector4d(-1.0, 0, 0, 0));
  EXPECT_NEAR((low.rotor_speeds.array() - f.p.min_speed).abs().maxCoeff(), 0.0, 1e-9);
}

// The per-call form with another time constant (an online estimate) and a scale on
// G2 solves w = G1 n^2 + scale G2 (n - n_f) / tau exactly; with the model's tau and
// scale 1 it is the INDI form, with scale 0 the steady form.
TEST(RotorAllocation, PerCallTimeConstantAndReactionScaleAreSolvedExactly) {
  Fixture f;
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> speed(f.p.min_speed * 1.01, f.p.max_speed * 0.99), step(-300.0, 300.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector4d n(speed(random), speed(random), speed(random), speed(random));
    const Eigen::Vector4d current = n + Eigen::Vector4d(step(random), step(random), step(random), step(random));
    for (double tau : {0.5 * f.p.time_constant, 2.5 * f.p.time_constant}) {
      for (double scale : {0.5, 1.0}) {
        const Eigen::Vector4d wrench = f.model.g1() * n.cwiseProduct(n) + scale * f.model.g2() * (n - current) / tau;
        const Allocation a = f.allocator.allocate(wrench, current, tau, scale);
        ASSERT_NEAR((a.rotor_speeds - n).cwiseAbs().maxCoeff() / n.minCoeff(), 0.0, 1e-9) << trial;
        EXPECT_NEAR((a.wrench - wrench).norm(), 0.0, 1e-9 * wrench.norm());
      }
    }
    const Eigen::Vector4d wrench = f.model.wrench(n, (n - current) / f.p.time_constant);
    EXPECT_EQ(f.allocator.allocate(wrench, current, f.p.time_constant, 1.0).rotor_speeds,
              f.allocator.allocate(wrench, current).rotor_speeds);
    EXPECT_EQ(f.allocator.allocate(wrench, current, f.p.time_constant, 0.0).rotor_speeds,
              f.allocator.allocate_steady(wrench).rotor_speeds);
  }
}
