// The analytic gradient of TrajectoryCost against central finite differences, for the
// full cost and for each term alone, on random seeds with obstacles near the path.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "autotrans/planner/esdf.hpp"
#include "optimizer_test_support.hpp"

namespace autotrans::planner {
namespace {

using test::balls_near_path;
using test::central_differences;
using test::random_seed;
using test::relative_error;

constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-6;

// Limits tight enough that every feasibility term is active on the random seeds.
TrajectoryCostParams active_params() {
  TrajectoryCostParams p;
  p.limits.thrust_min = 13.0;
  p.limits.thrust_max = 15.0;
  p.limits.max_tilt = 8.0 * M_PI / 180.0;
  p.limits.max_speed = 1.6;
  p.limits.max_acceleration = 0.8;
  p.limits.taut_margin = 9.8;  // a_L.z >= -0.01 m/s^2
  // Weights of order one keep the terms comparable; smoothing widths small enough that
  // both the cubic and the linear branch of phi occur.
  p.energy_weight = 1e-3;
  p.time_weight = 2.0;
  p.collision = {5.0, 0.05};
  p.feasibility = {{1.0, 0.5}, {10.0, 0.01}, {1.0, 0.1}, {1.0, 0.1}, {1.0, 0.1}};
  return p;
}

// Leaves only the term selected by `keep` with a nonzero weight.
TrajectoryCostParams only(const std::string& term) {
  TrajectoryCostParams p = active_params();
  if (term != "energy") p.energy_weight = 0.0;
  if (term != "time") p.time_weight = 0.0;
  if (term != "collision") p.collision.weight = 0.0;
  if (term != "thrust") p.feasibility.thrust.weight = 0.0;
  if (term != "tilt") p.feasibility.tilt.weight = 0.0;
  if (term != "speed") p.feasibility.speed.weight = 0.0;
  if (term != "acceleration") p.feasibility.acceleration.weight = 0.0;
  if (term != "cable_taut") p.feasibility.cable_taut.weight = 0.0;
  return p;
}

struct GradientCheck {
  double error;
  double cost;
  CostBreakdown breakdown;
};

GradientCheck check_gradient(const TrajectoryCostParams& params, const ClearanceField& field,
                             const OptimizationSeed& seed) {
  TrajectoryCost cost(params, field);
  cost.set_boundary(seed.head, seed.tail, static_cast<int>(seed.durations.size()));
  Eigen::VectorXd x, analytic;
  cost.pack(seed.points, seed.durations, x);
  const double value = cost(x, analytic);
  const CostBreakdown breakdown = cost.breakdown();
  const Eigen::VectorXd numeric = central_differences(cost, x, kStep);
  return {relative_error(analytic, numeric), value, breakdown};
}

TEST(TrajectoryCostGradient, FullCostMatchesCentralDifferencesOnRandomScenes) {
  for (int pieces : {1, 2, 3, 5, 8}) {
    for (unsigned s = 0; s < 4; ++s) {
      const OptimizationSeed seed = random_seed(pieces, 100 * pieces + s);
      const test::BallField field = balls_near_path(seed, 3 + pieces, 7 * s + pieces);
      const GradientCheck check = check_gradient(active_params(), field, seed);
      EXPECT_LT(check.error, kTolerance) << "M = " << pieces << " seed " << s;
      EXPECT_GT(check.breakdown.collision, 0.0) << "no bubble near an obstacle, M = " << pieces;
      EXPECT_GT(check.breakdown.feasibility, 0.0);
      EXPECT_NEAR(check.breakdown.total(), check.cost, 1e-12 * std::abs(check.cost));
    }
  }
}

TEST(TrajectoryCostGradient, EachTermAloneMatchesCentralDifferences) {
  for (const std::string term : {"energy", "time", "collision", "thrust", "tilt", "speed",
                                 "acceleration", "cable_taut"}) {
    for (int pieces : {1, 3, 6}) {
      for (unsigned s = 0; s < 3; ++s) {
        const OptimizationSeed seed = random_seed(pieces, 1000 + 10 * pieces + s);
        const test::BallField field = balls_near_path(seed, 3 + pieces, 31 * s + pieces);
        const GradientCheck check = check_gradient(only(term), field, seed);
        EXPECT_GT(check.cost, 0.0) << term << " inactive, M = " << pieces << " seed " << s;
        EXPECT_LT(check.error, kTolerance) << term << ", M = " << pieces << " seed " << s;
      }
    }
  }
}

scenario::Scenario three_boxes(double half_width = 3.0, double height = 4.0) {
  scenario::Scenario problem;
  problem.name = "gradient";
  problem.bounds = {Eigen::Vector3d(-2.0, -half_width, 0.0), Eigen::Vector3d(12.0, half_width, height)};
  problem.start.payload = Eigen::Vector3d(0.0, 0.0, 1.5);
  problem.goal.payload = Eigen::Vector3d(9.0, 0.0, 1.5);
  problem.obstacles.push_back(scenario::AxisAlignedBox{{1.3, 0.25, 0.0}, {1.8, 1.0, 4.0}});
  problem.obstacles.push_back(scenario::AxisAlignedBox{{3.0, -1.0, 2.1}, {4.0, 1.0, 2.6}});
  problem.obstacles.push_back(scenario::AxisAlignedBox{{5.5, -0.9, 0.0}, {6.2, -0.15, 3.0}});
  return problem;
}

// The ESDF, counting queries, with its Lipschitz bound declared or hidden (no skipping).
class CountingField final : public ClearanceField {
 public:
  CountingField(const Esdf& esdf, bool declare_bound) : esdf_(esdf), declare_bound_(declare_bound) {}
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    ++queries;
    return esdf_.distance(p, gradient);
  }
  double lipschitz_bound() const override {
    return declare_bound_ ? Esdf::kLipschitzBound : ClearanceField::lipschitz_bound();
  }
  mutable long queries = 0;

 private:
  const Esdf& esdf_;
  bool declare_bound_;
};

// Skipping bubbles that the cable midpoint's clearance proves clear changes nothing: the
// same cost and gradient to the last bit, with far fewer field queries (random seeds,
// boxes near some pieces only, the bounds' walls 6 m away).
TEST(TrajectoryCostGradient, SkippingProvablyClearBubblesIsExact) {
  const scenario::Scenario problem = three_boxes(6.0, 6.0);
  const scenario::World world(problem);
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, EsdfParams{0.1, 3.0});
  const CountingField every(esdf, false);
  const CountingField skipping(esdf, true);
  EXPECT_EQ(ClearanceFieldRef<Esdf>(esdf).lipschitz_bound(), Esdf::kLipschitzBound);
  TrajectoryCostParams params = active_params();
  for (int pieces : {2, 4, 6}) {
    for (unsigned trial = 0; trial < 5; ++trial) {
      const OptimizationSeed seed = random_seed(pieces, 900 + 10 * pieces + trial);
      TrajectoryCost reference(params, every), fast(params, skipping);
      for (TrajectoryCost* cost : {&reference, &fast}) cost->set_boundary(seed.head, seed.tail, pieces);
      Eigen::VectorXd x, gradient_reference, gradient_fast;
      reference.pack(seed.points, seed.durations, x);
      const double value_reference = reference(x, gradient_reference);
      const double value_fast = fast(x, gradient_fast);
      EXPECT_EQ(value_reference, value_fast) << pieces << " " << trial;
      EXPECT_EQ(reference.breakdown().collision, fast.breakdown().collision);
      EXPECT_EQ((gradient_reference - gradient_fast).cwiseAbs().maxCoeff(), 0.0) << pieces << " " << trial;
    }
  }
  EXPECT_LT(10 * skipping.queries, 9 * every.queries);  // at least a tenth saved (26 % measured)
}

// Spreading the pieces over threads changes nothing: every term, the total and the
// gradient are the same bits with 1, 2 and 3 threads (each piece writes only its own
// rows; the totals are summed in piece order).
TEST(TrajectoryCostGradient, ThreadsGiveTheSameBits) {
  const scenario::Scenario problem = three_boxes();
  const scenario::World world(problem);
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, EsdfParams{0.1, 3.0});
  const ClearanceFieldRef<Esdf> field(esdf);
  TrajectoryCostParams params = active_params();
  TrajectoryCostParams two = params, three = params;
  two.threads = 2;
  three.threads = 3;
  for (int pieces : {1, 3, 7, 12}) {
    const OptimizationSeed seed = random_seed(pieces, 700 + pieces);
    TrajectoryCost one_thread(params, field), two_threads(two, field), three_threads(three, field);
    for (TrajectoryCost* cost : {&one_thread, &two_threads, &three_threads}) {
      cost->set_boundary(seed.head, seed.tail, pieces);
    }
    Eigen::VectorXd x, reference, gradient;
    one_thread.pack(seed.points, seed.durations, x);
    for (int repeat = 0; repeat < 50; ++repeat) {
      x(repeat % x.size()) += 1e-3;  // new coefficients every time
      const double value = one_thread(x, reference);
      for (TrajectoryCost* cost : {&two_threads, &three_threads}) {
        ASSERT_EQ((*cost)(x, gradient), value) << "M = " << pieces << ", repeat " << repeat;
        ASSERT_EQ(cost->breakdown().collision, one_thread.breakdown().collision);
        ASSERT_EQ(cost->breakdown().feasibility, one_thread.breakdown().feasibility);
        ASSERT_EQ((gradient - reference).cwiseAbs().maxCoeff(), 0.0) << "M = " << pieces;
      }
    }
    EXPECT_GT(one_thread.breakdown().collision, 0.0) << "M = " << pieces;
    EXPECT_GT(one_thread.breakdown().feasibility, 0.0) << "M = " << pieces;
  }
  params.threads = 0;
  EXPECT_THROW(TrajectoryCost(params, field), std::invalid_argument);
}

// The same with the ESDF of boxes (trilinear interpolant, C0 gradient across voxel faces:
// a difference step of 1e-6 m rarely straddles a face; the seeds are fixed).
TEST(TrajectoryCostGradient, FullCostWithAnEsdfOfBoxesMatchesCentralDifferences) {
  const scenario::Scenario problem = three_boxes();
  const scenario::World world(problem);
  const Esdf esdf(world, problem.bounds.min, problem.bounds.max, EsdfParams{0.1, 3.0});
  const ClearanceFieldRef<Esdf> field(esdf);
  for (int pieces : {2, 4, 6}) {
    const OptimizationSeed seed = random_seed(pieces, 500 + pieces);
    const GradientCheck check = check_gradient(active_params(), field, seed);
    EXPECT_GT(check.breakdown.collision, 0.0) << "M = " << pieces;
    EXPECT_LT(check.error, kTolerance) << "M = " << pieces;
  }
}

}  // namespace
}  // namespace autotrans::planner
