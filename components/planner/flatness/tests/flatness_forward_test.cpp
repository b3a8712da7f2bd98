// Forward flatness map: geometry, hover, force balance, and agreement with
// numerical time differentiation along random degree-7 polynomial trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "autotrans/planner/flatness.hpp"
#include "random_trajectory.hpp"

namespace autotrans::planner {
namespace {

using testing::RandomTrajectory;

constexpr int kSeeds = 40;
constexpr double kTimes[] = {0.1, 0.37, 0.62, 0.9};
constexpr double kStep = 1e-5;  // central difference step in time, s

// |expected - actual| <= tol * max(1, |expected|), component-wise via the inf-norm.
void expect_close(const Eigen::Vector3d& expected, const Eigen::Vector3d& actual, double tol,
                  const std::string& what) {
  const double scale = std::max(1.0, expected.lpNorm<Eigen::Infinity>());
  EXPECT_LE((expected - actual).lpNorm<Eigen::Infinity>(), tol * scale)
      << what << "\nexpected " << expected.transpose() << "\nactual   " << actual.transpose();
}

Eigen::Vector3d central_difference(const std::function<Eigen::Vector3d(double)>& f, double t) {
  return (f(t + kStep) - f(t - kStep)) / (2.0 * kStep);
}

TEST(SystemParams, ValidateNamesTheField) {
  SystemParams params;
  EXPECT_NO_THROW(params.validate());
  params.payload_mass = -0.1;
  try {
    params.validate();
    FAIL() << "negative payload mass accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("payload_mass"), std::string::npos) << e.what();
  }
  params = SystemParams{};
  params.cable_length = std::nan("");
  EXPECT_THROW(FlatnessMap{params}, std::invalid_argument);
}

TEST(FlatnessForward, CableIsUnitAndQuadrotorIsCableLengthAway) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    const RandomTrajectory trajectory(seed, 3.0);
    for (double t : kTimes) {
      const PayloadDerivatives d = trajectory.sample(t);
      const FlatState s = map.forward(d);
      EXPECT_NEAR(s.cable_direction.norm(), 1.0, 1e-12);
      EXPECT_NEAR((s.quadrotor_position - d.position).norm(), map.params().cable_length, 1e-12);
      // rho . rho_dot = 0 and rho . rho_ddot = -|rho_dot|^2 (derivatives of |rho|^2 = 1).
      EXPECT_NEAR(s.cable_direction.dot(s.cable_direction_rate), 0.0, 1e-12);
      EXPECT_NEAR(s.cable_direction.dot(s.cable_direction_acceleration),
                  -s.cable_direction_rate.squaredNorm(), 1e-10);
      EXPECT_NEAR(s.collective_thrust, s.thrust_vector.norm(), 1e-12);
    }
  }
}

TEST(FlatnessForward, HoverHangsStraightDownWithFullWeightThrust) {
  const SystemParams params;
  const FlatnessMap map(params);
  PayloadDerivatives d;
  d.position = Eigen::Vector3d(1.0, -2.0, 0.5);
  const FlatState s = map.forward(d);
  const double g = params.gravity;
  expect_close(Eigen::Vector3d(0, 0, -1), s.cable_direction, 1e-15, "rho");
  expect_close(Eigen::Vector3d(1.0, -2.0, 0.5 + params.cable_length), s.quadrotor_position, 1e-15,
               "x_Q");
  expect_close(Eigen::Vector3d(0, 0, (params.quadrotor_mass + params.payload_mass) * g),
               s.thrust_vector, 1e-14, "thrust");
  EXPECT_NEAR(s.collective_thrust, (1.150 + 0.283) * 9.81, 1e-12);
  EXPECT_NEAR(s.cable_tension, 0.283 * 9.81, 1e-12);
  EXPECT_NEAR(s.attitude.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  EXPECT_NEAR(s.body_rates.norm(), 0.0, 1e-15);
  EXPECT_NEAR(s.cable_direction_rate.norm() + s.cable_direction_acceleration.norm(), 0.0, 1e-15);

  // Yaw only turns the hovering body about +z; a yaw rate appears as a pure body z rate.
  d.yaw = 0.7;
  d.yaw_rate = -0.4;
  const FlatState turned = map.forward(d);
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(turned.attitude.angularDistance(yawed), 0.0, 1e-12);
  expect_close(Eigen::Vector3d(0, 0, -0.4), turned.body_rates, 1e-14, "hover yaw rate");
}

TEST(FlatnessForward, ForcesBalanceOnPayloadAndQuadrotor) {
  const SystemParams params;
  const FlatnessMap map(params);
  const Eigen::Vector3d gravity(0, 0, -params.gravity);
  for (int seed = 0; seed < kSeeds; ++seed) {
    const PayloadDerivatives d = RandomTrajectory(seed, 3.0).sample(0.5);
    const FlatState s = map.forward(d);
    // Payload pulled toward the quadrotor: m_L a_L = m_L g_vec - T rho.
    expect_close(params.payload_mass * d.acceleration,
                 params.payload_mass * gravity - s.cable_tension * s.cable_direction, 1e-12,
                 "payload balance");
    // Quadrotor pulled toward the payload: m_Q a_Q = F + m_Q g_vec + T rho.
    expect_close(params.quadrotor_mass * s.quadrotor_acceleration,
                 s.thrust_vector + params.quadrotor_mass * gravity +
                     s.cable_tension * s.cable_direction,
                 1e-11, "quadrotor balance");
    EXPECT_GT(s.cable_tension, 0.0);
    // The paper's rigid-rod dynamics, eqs. (1) and (2):
    //   (m_Q + m_L)(a_L + g e_z) = (rho . F - m_Q l |rho_dot|^2) rho
    //   m_Q l rho_ddot + m_Q l |rho_dot|^2 rho = rho x (rho x F)
    const double m_q = params.quadrotor_mass;
    const double l = params.cable_length;
    const Eigen::Vector3d& rho = s.cable_direction;
    const double rate_sq = s.cable_direction_rate.squaredNorm();
    expect_close((m_q + params.payload_mass) * (d.acceleration - gravity),
                 (rho.dot(s.thrust_vector) - m_q * l * rate_sq) * rho, 1e-11, "eq. (1)");
    expect_close(m_q * l * s.cable_direction_acceleration + m_q * l * rate_sq * rho,
                 rho.cross(rho.cross(s.thrust_vector)), 1e-11, "eq. (2)");
  }
}

TEST(FlatnessForward, RatesMatchNumericalTimeDerivatives) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    const RandomTrajectory trajectory(seed, 3.0);
    const auto state_at = [&](double t) { return map.forward(trajectory.sample(t)); };
    for (double t : kTimes) {
      const FlatState s = state_at(t);
      const std::string where = "seed " + std::to_string(seed) + " t " + std::to_string(t);
      expect_close(central_difference([&](double u) { return state_at(u).cable_direction; }, t),
                   s.cable_direction_rate, 1e-6, "rho_dot " + where);
      expect_close(
          central_difference([&](double u) { return state_at(u).cable_direction_rate; }, t),
          s.cable_direction_acceleration, 1e-6, "rho_ddot " + where);
      expect_close(central_difference([&](double u) { return state_at(u).quadrotor_position; }, t),
                   s.quadrotor_velocity, 1e-6, "v_Q " + where);
      expect_close(central_difference([&](double u) { return state_at(u).quadrotor_velocity; }, t),
                   s.quadrotor_acceleration, 1e-6, "a_Q " + where);

      // Body rates: R^T dR/dt = [omega]_x, read off the skew part of the difference.
      const Eigen::Matrix3d rotation = s.attitude.toRotationMatrix();
      const Eigen::Matrix3d rotation_rate = (state_at(t + kStep).attitude.toRotationMatrix() -
                                             state_at(t - kStep).attitude.toRotationMatrix()) /
                                            (2.0 * kStep);
      const Eigen::Matrix3d skew = rotation.transpose() * rotation_rate;
      const Eigen::Vector3d numeric_rates(skew(2, 1), skew(0, 2), skew(1, 0));
      expect_close(numeric_rates, s.body_rates, 1e-6, "body rates " + where);
      // and the thrust direction moves as omega x z_B.
      const Eigen::Vector3d z_rate = central_difference(
          [&](double u) { return Eigen::Vector3d(state_at(u).thrust_vector.normalized()); }, t);
      expect_close(z_rate, rotation * s.body_rates.cross(Eigen::Vector3d::UnitZ()), 1e-6,
                   "z_B rate " + where);
    }
  }
}

TEST(FlatnessForward, AttitudeFollowsThrustAndYaw) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    const PayloadDerivatives d = RandomTrajectory(seed, 3.0).sample(0.3);
    const FlatState s = map.forward(d);
    const Eigen::Matrix3d rotation = s.attitude.toRotationMatrix();
    expect_close(s.thrust_vector.normalized(), rotation.col(2), 1e-12, "body z = thrust axis");
    // psi is the yaw of the Z-X-Y Euler decomposition R = Rz(psi) Rx(roll) Ry(pitch):
    // R e_y = (-sin psi cos roll, cos psi cos roll, sin roll).
    const double heading = std::atan2(-rotation(0, 1), rotation(1, 1));
    EXPECT_NEAR(std::remainder(heading - d.yaw, 2.0 * std::numbers::pi), 0.0, 1e-12);
    // Equivalently y_B is perpendicular to x_C = (cos psi, sin psi, 0).
    EXPECT_NEAR(rotation.col(1).dot(Eigen::Vector3d(std::cos(d.yaw), std::sin(d.yaw), 0)), 0.0,
                1e-12);
  }
}

TEST(FlatnessForward, HorizontalThrustAlongHeadingUsesFallbackFrame) {
  const SystemParams params;
  const FlatnessMap map(params);
  PayloadDerivatives d;
  d.acceleration = Eigen::Vector3d(5.0, 0.0, -params.gravity);  // w = (5, 0, 0): F along +x
  const FlatState s = map.forward(d);
  const Eigen::Matrix3d rotation = s.attitude.toRotationMatrix();
  expect_close(Eigen::Vector3d::UnitX(), rotation.col(2), 1e-12, "z_B");
  expect_close(Eigen::Vector3d::UnitY(), rotation.col(1), 1e-12, "y_B = y_C");
  EXPECT_NEAR((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
}

TEST(FlatnessForward, CrackleOnlyChangesBodyRates) {
  const FlatnessMap map(SystemParams{});
  PayloadDerivatives d = RandomTrajectory(7, 3.0).sample(0.4);
  const FlatState with = map.forward(d);
  d.crackle.setZero();
  const FlatState without = map.forward(d);
  EXPECT_EQ((with.thrust_vector - without.thrust_vector).norm(), 0.0);
  EXPECT_EQ((with.quadrotor_acceleration - without.quadrotor_acceleration).norm(), 0.0);
  EXPECT_EQ(with.attitude.angularDistance(without.attitude), 0.0);
  EXPECT_GT((with.body_rates - without.body_rates).norm(), 1e-6);
}

TEST(FlatnessForward, CablePointInterpolatesPayloadToQuadrotor) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    const PayloadDerivatives d = RandomTrajectory(seed, 3.0).sample(0.6);
    const FlatState s = map.forward(d);
    expect_close(d.position, map.cable_point(d.position, d.acceleration, 0.0), 1e-15, "s=0");
    expect_close(s.quadrotor_position, map.cable_point(d.position, d.acceleration, 1.0), 1e-14,
                 "s=1");
    expect_close(0.5 * (d.position + s.quadrotor_position),
                 map.cable_point(d.position, d.acceleration, 0.5), 1e-14, "s=0.5");
    expect_close(s.cable_direction, map.cable_direction(d.acceleration), 1e-15, "rho");
    expect_close(s.thrust_vector, map.thrust_vector(d.acceleration, d.jerk, d.snap), 1e-15, "F");
  }
}

}  // namespace
}  // namespace autotrans::planner
