// Reverse-mode FlatnessMap::backward and the cable-point Jacobian against central
// finite differences, at random states over many seeds.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>

#include "autotrans/planner/flatness.hpp"
#include "random_trajectory.hpp"

namespace autotrans::planner {
namespace {

using testing::RandomTrajectory;

constexpr int kSeeds = 200;
constexpr double kRelativeTolerance = 1e-6;

// The 15 differentiable inputs of the map, in the order of PayloadGradient.
std::array<Eigen::Vector3d*, 5> inputs(PayloadDerivatives& d) {
  return {&d.position, &d.velocity, &d.acceleration, &d.jerk, &d.snap};
}
std::array<const Eigen::Vector3d*, 5> inputs(const PayloadGradient& g) {
  return {&g.position, &g.velocity, &g.acceleration, &g.jerk, &g.snap};
}

Eigen::Vector3d random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  return Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
}

// The scalar L = sum over fields of upstream . field.
double contract(const FlatStateGradient& upstream, const FlatState& s) {
  return upstream.cable_direction.dot(s.cable_direction) +
         upstream.cable_direction_rate.dot(s.cable_direction_rate) +
         upstream.cable_direction_acceleration.dot(s.cable_direction_acceleration) +
         upstream.quadrotor_position.dot(s.quadrotor_position) +
         upstream.quadrotor_velocity.dot(s.quadrotor_velocity) +
         upstream.quadrotor_acceleration.dot(s.quadrotor_acceleration) +
         upstream.thrust_vector.dot(s.thrust_vector) + upstream.cable_tension * s.cable_tension;
}

// Compares backward() with central differences of contract(upstream, forward(d)).
// Tolerance: 1e-6 relative to the largest gradient component (so components that
// are exactly zero are still checked to that absolute level).
void check_backward(const FlatnessMap& map, const PayloadDerivatives& d,
                    const FlatStateGradient& upstream, const std::string& what) {
  PayloadGradient analytic;
  map.backward(d, upstream, analytic);
  double scale = 0.0;
  for (const Eigen::Vector3d* g : inputs(analytic)) scale = std::max(scale, g->lpNorm<Eigen::Infinity>());
  scale = std::max(scale, 1e-3);

  const auto analytic_inputs = inputs(analytic);
  for (int block = 0; block < 5; ++block) {
    for (int axis = 0; axis < 3; ++axis) {
      PayloadDerivatives plus = d;
      PayloadDerivatives minus = d;
      const double step = 1e-5 * std::max(1.0, std::abs((*inputs(plus)[block])(axis)));
      (*inputs(plus)[block])(axis) += step;
      (*inputs(minus)[block])(axis) -= step;
      const double numeric =
          (contract(upstream, map.forward(plus)) - contract(upstream, map.forward(minus))) /
          (2.0 * step);
      EXPECT_LE(std::abs(numeric - (*analytic_inputs[block])(axis)), kRelativeTolerance * scale)
          << what << " block " << block << " axis " << axis << " numeric " << numeric
          << " analytic " << (*analytic_inputs[block])(axis);
    }
  }
}

TEST(FlatnessGradient, BackwardMatchesFiniteDifferencesForAllOutputsTogether) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(1000 + seed);
    const PayloadDerivatives d = RandomTrajectory(seed, 3.0).sample(0.25 + 0.5 * (seed % 3) / 2.0);
    FlatStateGradient upstream;
    upstream.cable_direction = random_vector(rng);
    upstream.cable_direction_rate = random_vector(rng);
    upstream.cable_direction_acceleration = random_vector(rng);
    upstream.quadrotor_position = random_vector(rng);
    upstream.quadrotor_velocity = random_vector(rng);
    upstream.quadrotor_acceleration = random_vector(rng);
    upstream.thrust_vector = random_vector(rng);
    upstream.cable_tension = random_vector(rng).x();
    check_backward(map, d, upstream, "seed " + std::to_string(seed));
  }
}

// One output at a time, so errors cannot cancel between outputs.
TEST(FlatnessGradient, BackwardMatchesFiniteDifferencesPerOutput) {
  SystemParams params;
  params.quadrotor_mass = 1.7;
  params.payload_mass = 0.45;
  params.cable_length = 1.1;
  const FlatnessMap map(params);
  for (int seed = 0; seed < kSeeds / 4; ++seed) {
    std::mt19937 rng(5000 + seed);
    const PayloadDerivatives d = RandomTrajectory(300 + seed, 3.0).sample(0.7);
    for (int field = 0; field < 8; ++field) {
      FlatStateGradient upstream;
      const Eigen::Vector3d direction = random_vector(rng);
      switch (field) {
        case 0: upstream.cable_direction = direction; break;
        case 1: upstream.cable_direction_rate = direction; break;
        case 2: upstream.cable_direction_acceleration = direction; break;
        case 3: upstream.quadrotor_position = direction; break;
        case 4: upstream.quadrotor_velocity = direction; break;
        case 5: upstream.quadrotor_acceleration = direction; break;
        case 6: upstream.thrust_vector = direction; break;
        default: upstream.cable_tension = direction.x(); break;
      }
      check_backward(map, d, upstream, "seed " + std::to_string(seed) + " field " + std::to_string(field));
    }
  }
}

TEST(FlatnessGradient, BackwardAccumulatesIntoResult) {
  const FlatnessMap map(SystemParams{});
  const PayloadDerivatives d = RandomTrajectory(3, 3.0).sample(0.5);
  FlatStateGradient upstream;
  upstream.thrust_vector = Eigen::Vector3d(0.3, -0.2, 1.0);
  PayloadGradient fresh;
  map.backward(d, upstream, fresh);
  PayloadGradient prefilled;
  prefilled.snap = Eigen::Vector3d(1.0, 2.0, 3.0);
  map.backward(d, upstream, prefilled);
  EXPECT_NEAR((prefilled.snap - fresh.snap - Eigen::Vector3d(1.0, 2.0, 3.0)).norm(), 0.0, 1e-15);
  EXPECT_GT(fresh.snap.norm(), 1e-3);  // thrust depends on snap through rho_ddot
}

TEST(FlatnessGradient, CablePointJacobianMatchesFiniteDifferences) {
  const FlatnessMap map(SystemParams{});
  for (int seed = 0; seed < kSeeds; ++seed) {
    const PayloadDerivatives d = RandomTrajectory(seed, 3.0).sample(0.45);
    const double s = (seed % 11) / 10.0;
    const Eigen::Matrix3d analytic = map.cable_point_jacobian(d.acceleration, s);
    Eigen::Matrix3d numeric;
    for (int axis = 0; axis < 3; ++axis) {
      const double step = 1e-5;
      Eigen::Vector3d plus = d.acceleration;
      Eigen::Vector3d minus = d.acceleration;
      plus(axis) += step;
      minus(axis) -= step;
      numeric.col(axis) =
          (map.cable_point(d.position, plus, s) - map.cable_point(d.position, minus, s)) / (2.0 * step);
    }
    const double scale = std::max(analytic.lpNorm<Eigen::Infinity>(), 1e-3);
    EXPECT_LE((numeric - analytic).lpNorm<Eigen::Infinity>(), kRelativeTolerance * scale)
        << "seed " << seed << " s " << s;
  }
}

}  // namespace
}  // namespace autotrans::planner
