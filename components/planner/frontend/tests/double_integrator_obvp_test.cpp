#include "autotrans/planner/double_integrator_obvp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace autotrans::planner {
namespace {

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  return {uniform(rng), uniform(rng), uniform(rng)};
}

TEST(DoubleIntegratorObvp, CubicMeetsBoundaryConditionsAndItsEffortIsTheClosedForm) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p0 = random_vector(rng, 5.0), v0 = random_vector(rng, 3.0);
    const Eigen::Vector3d p1 = random_vector(rng, 5.0);
    const double T = 0.3 + 4.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const CubicSegment cubic = obvp_cubic_to_rest(p0, v0, p1, T);
    EXPECT_LT((cubic.position(0.0) - p0).norm(), 1e-12);
    EXPECT_LT((cubic.velocity(0.0) - v0).norm(), 1e-12);
    EXPECT_LT((cubic.position(T) - p1).norm(), 1e-9);
    EXPECT_LT(cubic.velocity(T).norm(), 1e-9);
    // Effort by Simpson's rule (exact for the quadratic |a|^2) against the polynomial form
    // and against J(T) - lambda_T T.
    const double simpson = T / 6.0 *
                           (cubic.acceleration(0.0).squaredNorm() +
                            4.0 * cubic.acceleration(T / 2).squaredNorm() +
                            cubic.acceleration(T).squaredNorm());
    EXPECT_NEAR(cubic.control_effort(), simpson, 1e-9 * std::max(1.0, simpson));
    const double lambda = 3.0;
    EXPECT_NEAR(obvp_cost_at_rest(p1 - p0, v0, lambda, T) - lambda * T, simpson,
                1e-9 * std::max(1.0, simpson));
  }
}

TEST(DoubleIntegratorObvp, OptimumIsStationaryAndBelowEveryOtherDuration) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> log_scale(-3.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    // Mixed scales: near-goal states (|dp| ~ mm) with large speeds and the reverse.
    const Eigen::Vector3d dp = random_vector(rng, std::pow(10.0, log_scale(rng)));
    const Eigen::Vector3d v0 = random_vector(rng, 3.0 * std::pow(10.0, log_scale(rng)));
    const double lambda = std::pow(10.0, std::uniform_real_distribution<double>(-1.0, 2.0)(rng));
    const ObvpOptimum best = optimal_obvp_to_rest(dp, v0, lambda);
    ASSERT_GT(best.duration, 0.0);
    ASSERT_TRUE(std::isfinite(best.cost));
    EXPECT_NEAR(best.cost, obvp_cost_at_rest(dp, v0, lambda, best.duration), 1e-12 * best.cost);
    const double h = 1e-5 * best.duration;
    const double slope = (obvp_cost_at_rest(dp, v0, lambda, best.duration + h) -
                          obvp_cost_at_rest(dp, v0, lambda, best.duration - h)) / (2.0 * h);
    EXPECT_LT(std::abs(slope), 1e-5 * std::max(1.0, best.cost / best.duration));
    for (double T = 1e-4; T < 100.0; T *= 1.01) {
      ASSERT_GE(obvp_cost_at_rest(dp, v0, lambda, T), best.cost * (1.0 - 1e-12)) << "T " << T;
    }
  }
}

TEST(DoubleIntegratorObvp, FromRestTheOptimumIsTheClosedForm) {
  // v0 = 0: lambda T^4 = 36 |dp|^2 => T* = sqrt(6 |dp| / sqrt(lambda)), J* = (4/3) lambda T*.
  const Eigen::Vector3d dp(3.0, -4.0, 0.0);
  const double lambda = 2.5;
  const ObvpOptimum best = optimal_obvp_to_rest(dp, Eigen::Vector3d::Zero(), lambda);
  const double T = std::sqrt(6.0 * 5.0 / std::sqrt(lambda));
  EXPECT_NEAR(best.duration, T, 1e-12 * T);
  EXPECT_NEAR(best.cost, 4.0 / 3.0 * lambda * T, 1e-12 * best.cost);
}

TEST(DoubleIntegratorObvp, HeuristicIsBelowRandomFeasibleInputHistories) {
  // Any history "constant inputs, then the optimal shot" reaches the goal at rest, so its
  // cost bounds the unconstrained optimum from above.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d p0 = random_vector(rng, 5.0), v0 = random_vector(rng, 2.0);
    const Eigen::Vector3d goal = random_vector(rng, 5.0);
    const double lambda = 0.5 + 20.0 * unit(rng);
    const double heuristic = optimal_obvp_to_rest(goal - p0, v0, lambda).cost;
    Eigen::Vector3d p = p0, v = v0;
    double cost = 0.0;
    const int primitives = 1 + static_cast<int>(5 * unit(rng));
    for (int k = 0; k < primitives; ++k) {
      const Eigen::Vector3d u = random_vector(rng, 4.0);
      const double tau = 0.1 + 0.5 * unit(rng);
      const CubicSegment step = CubicSegment::constant_acceleration(p, v, u, tau);
      cost += step.control_effort() + lambda * tau;
      p = step.position(tau);
      v = step.velocity(tau);
    }
    const double shot_time = 0.2 + 5.0 * unit(rng);
    cost += obvp_cost_at_rest(goal - p, v, lambda, shot_time);
    EXPECT_LE(heuristic, cost * (1.0 + 1e-12));
  }
}

}  // namespace
}  // namespace autotrans::planner
