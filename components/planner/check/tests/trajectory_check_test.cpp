#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "autotrans/planner/trajectory_check.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

scenario::Scenario open_scene() {
  scenario::Scenario s;
  s.name = "check-test";
  s.bounds = {Vector3d(-2, -3, 0), Vector3d(12, 3, 4)};
  s.start = {Vector3d(0, 0, 1), 0};
  s.goal = {Vector3d(8, 0, 1), 0};
  return s;
}

// Rest-to-rest degree-7 polynomial from a to b in time T: a + (b - a) s(t/T),
// s(x) = 35x^4 - 84x^5 + 70x^6 - 20x^7 (zero velocity, acceleration and jerk at both ends).
PayloadTrajectory rest_to_rest(const Vector3d& a, const Vector3d& b, double duration) {
  PolynomialPiece piece;
  piece.duration = duration;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 8);
  piece.coefficients.col(0) = a;
  const double shape[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  for (int j = 4; j < 8; ++j) piece.coefficients.col(j) = (b - a) * shape[j] / std::pow(duration, j);
  return PayloadTrajectory({piece});
}

// x_L = x0 + a t^2 / 2: constant acceleration, so rho is constant and the thrust is
// (m_Q + m_L)(a + g e_z) exactly.
PayloadTrajectory constant_acceleration(const Vector3d& start, const Vector3d& a, double duration) {
  PolynomialPiece piece;
  piece.duration = duration;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 8);
  piece.coefficients.col(0) = start;
  piece.coefficients.col(2) = 0.5 * a;
  return PayloadTrajectory({piece});
}

TEST(TrajectoryCheck, SlowRestToRestInFreeSpaceIsValid) {
  const scenario::World world(open_scene());
  const double duration = 8.0;  // peak speed 8 m * 35/16 / 8 s = 2.1875 m/s
  const CheckReport report =
      check_trajectory(world, rest_to_rest(Vector3d(0, 0, 1), Vector3d(8, 0, 1), duration), CheckLimits(vehicle::default_vehicle()));
  EXPECT_TRUE(report.valid) << (report.failures.empty() ? "" : report.failures.front());
  EXPECT_NEAR(report.max_speed, 8.0 * 35.0 / 16.0 / duration, 1e-9);
  EXPECT_EQ(report.samples, 8001);
  // The payload 1 m above the floor: clearance 1 - r_L; the quadrotor l higher.
  EXPECT_NEAR(report.min_clearance_payload, 1.0 - 0.12, 1e-3);
}

TEST(TrajectoryCheck, ThrustAndTiltOfConstantAccelerationAreExact) {
  const scenario::World world(open_scene());
  const Vector3d a(2.0, 0.0, 0.5);
  const CheckReport report = check_trajectory(world, constant_acceleration(Vector3d(1, 0, 1), a, 1.0), CheckLimits(vehicle::default_vehicle()));
  const double mass = vehicle::default_vehicle().quad_mass + vehicle::default_vehicle().payload_mass;
  const double expected = mass * std::hypot(a.x(), a.z() + 9.81);
  EXPECT_NEAR(report.min_thrust, expected, 1e-5);
  EXPECT_NEAR(report.max_thrust, expected, 1e-5);
  EXPECT_NEAR(report.max_tilt_deg, std::atan2(a.x(), a.z() + 9.81) * 180 / std::numbers::pi, 1e-5);
  // Not at rest at either end: both are failures.
  ASSERT_FALSE(report.valid);
  EXPECT_NE(report.failures.front().find("does not start at rest"), std::string::npos);
}

TEST(TrajectoryCheck, TooFastIsRefusedWithTheWorstSpeed) {
  const scenario::World world(open_scene());
  const CheckReport report =
      check_trajectory(world, rest_to_rest(Vector3d(0, 0, 1), Vector3d(8, 0, 1), 4.0), CheckLimits(vehicle::default_vehicle()));
  ASSERT_FALSE(report.valid);
  bool found = false;
  for (const std::string& failure : report.failures) {
    if (failure.find("payload speed above v_max") != std::string::npos) {
      found = true;
      EXPECT_NE(failure.find("worst 4.375 m/s"), std::string::npos) << failure;
    }
  }
  EXPECT_TRUE(found);
}

TEST(TrajectoryCheck, AFallingPayloadIsNotTaut) {
  const scenario::World world(open_scene());
  const CheckReport report =
      check_trajectory(world, constant_acceleration(Vector3d(1, 0, 3), Vector3d(0, 0, -9.5), 0.2), CheckLimits(vehicle::default_vehicle()));
  ASSERT_FALSE(report.valid);
  EXPECT_NEAR(report.min_vertical_acceleration, -9.5, 1e-12);
  bool found = false;
  for (const std::string& failure : report.failures) found |= failure.find("cable not taut") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(TrajectoryCheck, AnObstacleOnlyTheCableMeetsIsAContact) {
  scenario::Scenario s = open_scene();
  // A thin bar across the path between payload and quadrotor heights: payload at
  // z = 1 (top 1.12), quadrotor at 1.668 (bottom 1.488); the bar spans z 1.25..1.35.
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(3.9, -1, 1.25), Vector3d(4.1, 1, 1.35)});
  const scenario::World world(s);
  const CheckReport report =
      check_trajectory(world, rest_to_rest(Vector3d(0, 0, 1), Vector3d(8, 0, 1), 8.0), CheckLimits(vehicle::default_vehicle()));
  ASSERT_FALSE(report.valid);
  EXPECT_LT(report.min_clearance_cable, 0.0);
  EXPECT_GT(report.min_clearance_payload, 0.0);
  EXPECT_GT(report.min_clearance_quadrotor, 0.0);
  EXPECT_NE(report.failures.front().find("cable touches a solid"), std::string::npos) << report.failures.front();
}

TEST(TrajectoryCheck, EndingShortOfTheGoalIsRefused) {
  const scenario::World world(open_scene());
  const CheckReport report =
      check_trajectory(world, rest_to_rest(Vector3d(0, 0, 1), Vector3d(7.9, 0, 1), 8.0), CheckLimits(vehicle::default_vehicle()));
  ASSERT_FALSE(report.valid);
  EXPECT_NE(report.failures.front().find("does not end at rest at goal.payload: 0.1 m away"), std::string::npos)
      << report.failures.front();
}

TEST(TrajectoryCheck, ScenarioLimitsOverrideTheVehicle) {
  scenario::Scenario s = open_scene();
  s.limits.a_max = 10.0;
  const CheckLimits limits = CheckLimits::for_vehicle(vehicle::default_vehicle(), s);
  EXPECT_EQ(limits.a_max, 10.0);
  EXPECT_EQ(limits.v_max, 3.0);
  CheckLimits bad(vehicle::default_vehicle());
  bad.sample_step = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// Skipping the clearance queries that cannot be below the smallest clearance changes
// nothing in the report: random scenes of boxes, cylinders and spheres, random
// rest-to-rest flights through them (fast ones swing the cable), compared against
// querying every sample: the same failures (first times, worst values), the same
// smallest clearances to the last bit, and far fewer queries.
TEST(TrajectoryCheck, SkippingFarSamplesGivesTheSameReportAsQueryingEverySample) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> x(1.0, 7.0), y(-2.0, 2.0), z(0.3, 3.0), size(0.1, 0.6), duration(3.0, 12.0);
  long queries_skipping = 0, queries_all = 0;
  int invalid = 0;
  for (int scene = 0; scene < 60; ++scene) {
    scenario::Scenario s = open_scene();
    for (int k = 0; k < 4; ++k) {
      const Vector3d centre(x(rng), y(rng), z(rng));
      switch (k % 3) {
        case 0: s.obstacles.push_back(scenario::AxisAlignedBox{centre, centre + Vector3d::Constant(size(rng))}); break;
        case 1: s.obstacles.push_back(scenario::Cylinder{centre.head<2>(), 0.5 * size(rng), 0.0, centre.z()}); break;
        default: s.obstacles.push_back(scenario::Sphere{centre, 0.5 * size(rng)}); break;
      }
    }
    const Vector3d from(0.0, y(rng), 1.0 + 0.5 * z(rng)), to(8.0, y(rng), 1.0 + 0.5 * z(rng));
    s.start.payload = from;
    s.goal.payload = to;
    const scenario::World world(s);
    const PayloadTrajectory flight = rest_to_rest(from, to, duration(rng));
    CheckLimits all_samples(vehicle::default_vehicle());
    all_samples.skip_far_samples = false;
    const CheckReport skipping = check_trajectory(world, flight, CheckLimits(vehicle::default_vehicle()));
    const CheckReport every = check_trajectory(world, flight, all_samples);
    EXPECT_EQ(skipping.failures, every.failures) << "scene " << scene;
    EXPECT_EQ(skipping.valid, every.valid);
    EXPECT_EQ(skipping.min_clearance_payload, every.min_clearance_payload) << "scene " << scene;
    EXPECT_EQ(skipping.min_clearance_cable, every.min_clearance_cable) << "scene " << scene;
    EXPECT_EQ(skipping.min_clearance_quadrotor, every.min_clearance_quadrotor) << "scene " << scene;
    EXPECT_EQ(every.clearance_queries, 3 * every.samples);
    queries_skipping += skipping.clearance_queries;
    queries_all += every.clearance_queries;
    invalid += every.valid ? 0 : 1;
  }
  EXPECT_GE(invalid, 10);   // contacts were among the cases compared
  EXPECT_LE(invalid, 50);   // and so were valid flights
  EXPECT_LT(queries_skipping, queries_all / 10);
  std::printf("clearance queries: %ld with skipping, %ld without; %d of 60 flights invalid\n", queries_skipping,
              queries_all, invalid);
}

}  // namespace
}  // namespace autotrans::planner

namespace autotrans::planner {
namespace {

// One global polynomial P(t) cut into pieces: piece i holds the Taylor coefficients
// P^(j)(s_i) / j! about its start s_i, so the pieces join exactly in every derivative.
PayloadTrajectory cut_polynomial(const Eigen::Matrix<double, 3, 8>& global, const std::vector<double>& durations) {
  std::vector<PolynomialPiece> pieces;
  double start = 0.0;
  for (double duration : durations) {
    PolynomialPiece piece;
    piece.duration = duration;
    piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 8);
    for (int j = 0; j < 8; ++j) {
      for (int n = j; n < 8; ++n) {
        double binomial = 1.0;  // C(n, j)
        for (int m = 0; m < j; ++m) binomial = binomial * (n - m) / (m + 1);
        piece.coefficients.col(j) += global.col(n) * binomial * std::pow(start, n - j);
      }
    }
    pieces.push_back(piece);
    start += duration;
  }
  return PayloadTrajectory(std::move(pieces));
}

// The check's sampled dynamics (forward piece cursor, shared half-step differences, tilt
// by its cosine) against the plain definition: every sample t_k = min(k dt, T) read with
// PayloadTrajectory::derivative, the quadrotor's acceleration as the central difference
// of derivative_extended positions at t_k -/+ dt/2. Random flights of 1 to 9 pieces whose
// duration is no multiple of dt, some fast enough to break limits, at dt = 2 and 1 ms.
TEST(TrajectoryCheck, SampledDynamicsMatchThePlainDefinition) {
  std::mt19937_64 rng(1214);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0), piece_duration(0.1037, 1.9);
  std::uniform_int_distribution<int> piece_count(1, 9);
  const scenario::World world(open_scene());
  CheckLimits limits(vehicle::default_vehicle());
  const double g = limits.gravity, l = limits.cable_length;
  int with_failures = 0;
  double max_thrust_seen = 0.0;
  for (int flight = 0; flight < 40; ++flight) {
    limits.sample_step = flight % 2 == 0 ? 0.002 : 0.001;  // the planner's step and the default
    const double h = 0.5 * limits.sample_step;
    std::vector<double> durations(static_cast<size_t>(piece_count(rng)));
    double total = 0.0;
    for (double& d : durations) total += (d = piece_duration(rng));
    // P(t) = sum_j c_j (t / total)^j with |c_j| up to 0.8 m.
    Eigen::Matrix<double, 3, 8> global;
    for (int j = 0; j < 8; ++j) {
      for (int a = 0; a < 3; ++a) global(a, j) = 0.8 * coefficient(rng) / std::pow(total, j);
    }
    global.col(0) += Vector3d(4.0, 0.0, 2.0);
    const PayloadTrajectory trajectory = cut_polynomial(global, durations);
    const CheckReport report = check_trajectory(world, trajectory, limits);
    // The start and end are not at rest (not what is compared here); count the rest.
    with_failures += std::any_of(report.failures.begin(), report.failures.end(),
                                 [](const std::string& f) { return f.rfind("does not", 0) != 0; });

    const auto quadrotor = [&](double t) {
      const Vector3d lift = trajectory.derivative_extended(t, 2) + g * Vector3d::UnitZ();
      return Vector3d(trajectory.derivative_extended(t, 0) + l * lift / lift.norm());
    };
    double max_speed = 0, max_acceleration = 0, min_thrust = 1e9, max_thrust = 0, max_tilt = 0, min_az = 1e9;
    const double T = trajectory.duration();
    const int steps = static_cast<int>(std::ceil(T / limits.sample_step));
    for (int k = 0; k <= steps; ++k) {
      const double t = std::min(k * limits.sample_step, T);
      const Vector3d a_l = trajectory.derivative(t, 2);
      const Vector3d a_q = (quadrotor(t + h) - 2.0 * quadrotor(t) + quadrotor(t - h)) / (h * h);
      const Vector3d thrust = limits.quadrotor_mass * (a_q + g * Vector3d::UnitZ()) +
                              limits.payload_mass * (a_l + g * Vector3d::UnitZ());
      max_speed = std::max(max_speed, trajectory.derivative(t, 1).norm());
      max_acceleration = std::max(max_acceleration, a_l.norm());
      min_thrust = std::min(min_thrust, thrust.norm());
      max_thrust = std::max(max_thrust, thrust.norm());
      max_tilt = std::max(max_tilt, std::acos(std::clamp(thrust.z() / thrust.norm(), -1.0, 1.0)) * 180.0 / std::numbers::pi);
      min_az = std::min(min_az, a_l.z());
    }
    EXPECT_EQ(report.samples, steps + 1);
    EXPECT_NEAR(report.max_speed, max_speed, 1e-12 * (1.0 + max_speed)) << "flight " << flight;
    EXPECT_NEAR(report.max_acceleration, max_acceleration, 1e-12 * (1.0 + max_acceleration));
    EXPECT_NEAR(report.min_vertical_acceleration, min_az, 1e-12 * (1.0 + std::abs(min_az)));
    // Differences of positions rounded differently: eps |x| / h^2 ~ 1e-8 m/s^2.
    EXPECT_NEAR(report.min_thrust, min_thrust, 1e-6) << "flight " << flight;
    EXPECT_NEAR(report.max_thrust, max_thrust, 1e-6) << "flight " << flight;
    EXPECT_NEAR(report.max_tilt_deg, max_tilt, 1e-6) << "flight " << flight;
    max_thrust_seen = std::max(max_thrust_seen, max_thrust);
  }
  std::printf("%d of 40 flights break a limit; largest thrust %.1f N\n", with_failures, max_thrust_seen);
  EXPECT_GE(with_failures, 5);  // limits were broken in some flights ...
  EXPECT_LE(with_failures, 35);  // ... and kept in others
}

}  // namespace
}  // namespace autotrans::planner

namespace autotrans::planner {
namespace {

// Start and goal given explicitly (replanning from the vehicle): the same report as a
// world whose scenario holds those endpoints, without building that world.
TEST(TrajectoryCheck, ExplicitEndpointsReplaceTheScenarios) {
  const scenario::World world(open_scene());  // start (0, 0, 1), goal (8, 0, 1)
  const Vector3d from(2, 1, 1.5), to(6, -1, 2);
  const PayloadTrajectory flight = rest_to_rest(from, to, 6.0);
  const CheckReport plain = check_trajectory(world, flight, CheckLimits(vehicle::default_vehicle()));
  EXPECT_FALSE(plain.valid);
  ASSERT_EQ(plain.failures.size(), 2u);  // neither starts nor ends where the scenario says
  EXPECT_NE(plain.failures[0].find("does not start at rest"), std::string::npos);
  EXPECT_NE(plain.failures[1].find("does not end at rest"), std::string::npos);
  const CheckReport explicit_ends = check_trajectory(world, flight, CheckLimits(vehicle::default_vehicle()), from, to);
  scenario::Scenario moved = open_scene();
  moved.start.payload = from;
  moved.goal.payload = to;
  const CheckReport reference = check_trajectory(scenario::World(moved), flight, CheckLimits(vehicle::default_vehicle()));
  EXPECT_TRUE(explicit_ends.valid) << (explicit_ends.failures.empty() ? "" : explicit_ends.failures.front());
  EXPECT_EQ(explicit_ends.failures, reference.failures);
  EXPECT_EQ(explicit_ends.min_clearance_cable, reference.min_clearance_cable);
  EXPECT_EQ(explicit_ends.max_thrust, reference.max_thrust);
}

}  // namespace
}  // namespace autotrans::planner
