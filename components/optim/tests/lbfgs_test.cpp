// L-BFGS: exact minimisers, weak-Wolfe acceptance, failure statuses, parameter checks.
#include "autotrans/optim/lbfgs.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_functions.hpp"

namespace autotrans::optim {
namespace {

using test::Quadratic;
using test::Rosenbrock;

Quadratic random_quadratic(int n, double condition) {
  Eigen::MatrixXd basis = Eigen::MatrixXd::Random(n, n);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd eigenvalues(n);
  for (int i = 0; i < n; ++i) eigenvalues(i) = std::pow(condition, double(i) / (n - 1));
  return {q * eigenvalues.asDiagonal() * q.transpose(), Eigen::VectorXd::Random(n)};
}

TEST(Lbfgs, QuadraticCostIsConsistent) {  // the fixture itself: minimum 0 at the centre
  std::srand(3);
  const Quadratic f = random_quadratic(5, 10.0);
  Eigen::VectorXd g(5);
  EXPECT_EQ(f(f.centre, g), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
  EXPECT_GT(f(Eigen::VectorXd::Zero(5), g), 0.0);
}

TEST(Lbfgs, ConvexQuadraticExactMinimiser) {
  std::srand(7);
  const Quadratic f = random_quadratic(30, 1e3);
  const Eigen::VectorXd& exact = f.centre;
  LbfgsParams params;
  params.gradient_tolerance = 1e-10;
  Lbfgs solver(30, params);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(30);
  const LbfgsResult result = solver.minimize(f, x);
  EXPECT_EQ(result.status, LbfgsStatus::kConverged) << to_string(result.status);
  EXPECT_LT((x - exact).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(Lbfgs, Rosenbrock2D) {
  LbfgsParams params;
  params.gradient_tolerance = 1e-10;
  Lbfgs solver(2, params);
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  const LbfgsResult result = solver.minimize(Rosenbrock{}, x);
  EXPECT_EQ(result.status, LbfgsStatus::kConverged) << to_string(result.status);
  EXPECT_LT((x.array() - 1.0).abs().maxCoeff(), 1e-6);
  EXPECT_LT(result.cost, 1e-12);
}

TEST(Lbfgs, Rosenbrock100D) {
  LbfgsParams params;
  params.gradient_tolerance = 1e-10;
  Lbfgs solver(100, params);
  Eigen::VectorXd x(100);
  for (int i = 0; i < 100; ++i) x(i) = i % 2 == 0 ? -1.2 : 1.0;
  const LbfgsResult result = solver.minimize(Rosenbrock{}, x);
  EXPECT_EQ(result.status, LbfgsStatus::kConverged) << to_string(result.status);
  EXPECT_LT((x.array() - 1.0).abs().maxCoeff(), 1e-6);
}

// Every accepted step satisfies f(x+td) <= f(x) + c1 t g.d and g(x+td).d >= c2 g.d, checked
// on a nonsmooth cost (a hinge penalty on top of Rosenbrock) where the search must bisect.
TEST(Lbfgs, AcceptedStepsSatisfyWeakWolfe) {
  LbfgsParams params;
  params.gradient_tolerance = 1e-8;
  params.max_iterations = 200;
  Lbfgs solver(4, params);
  const auto cost = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    double value = Rosenbrock{}(x, g);
    for (int i = 0; i < 4; ++i) {  // hinge: 10 max(0, 0.5 - x_i)
      if (x(i) < 0.5) {
        value += 10.0 * (0.5 - x(i));
        g(i) -= 10.0;
      }
    }
    return value;
  };
  Eigen::VectorXd x(4);
  x << -1.2, 1.0, -0.5, 2.0;
  int steps = 0;
  double worst_armijo = -1.0, worst_curvature = -1.0;
  const auto observer = [&](const LbfgsStep& step) {
    ++steps;
    ASSERT_LT(step.previous_slope, 0.0);
    // Recompute the trial cost independently of the solver's bookkeeping.
    Eigen::VectorXd g(4);
    EXPECT_DOUBLE_EQ(cost(step.x, g), step.cost);
    worst_armijo = std::max(worst_armijo, step.cost - step.previous_cost -
                                              params.armijo * step.step * step.previous_slope);
    worst_curvature = std::max(worst_curvature, params.wolfe * step.previous_slope - step.slope);
  };
  const LbfgsResult result = solver.minimize(cost, x, observer);
  EXPECT_GT(steps, 10);
  EXPECT_EQ(steps, result.iterations);
  EXPECT_LE(worst_armijo, 0.0);
  EXPECT_LE(worst_curvature, 0.0);
  EXPECT_LT(result.cost, 1e-6 + 0.0);  // minimiser x = 1 lies in the hinge-free region
}

// Reference for the direction L-BFGS should take: -H g with H built by explicit BFGS
// inverse updates H <- V' H V + rho s s', V = I - rho y s', rho = 1/(s.y), over the stored
// pairs oldest first, from H0 = (s.y / y.y) I of the newest pair (Nocedal & Wright eq. 7.19
// and 7.20). Dense matrices, independent of the solver's ring buffer and two-loop recursion.
struct Pair {
  Eigen::VectorXd s, y;
};
Eigen::VectorXd reference_direction(const std::vector<Pair>& pairs, const Eigen::VectorXd& g) {
  const Eigen::Index n = g.size();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Pair& newest = pairs.back();
  Eigen::MatrixXd h = newest.s.dot(newest.y) / newest.y.squaredNorm() * identity;
  for (const Pair& p : pairs) {
    const double rho = 1.0 / p.s.dot(p.y);
    const Eigen::MatrixXd v = identity - rho * p.y * p.s.transpose();
    h = (v.transpose() * h * v + rho * p.s * p.s.transpose()).eval();
  }
  return -h * g;
}

TEST(Lbfgs, ReferenceDirectionMatchesClosedForm) {  // the reference itself (review's pairs)
  // Two axis-aligned pairs of the quadratic diag(2, 3): H is exactly diag(1/2, 1/3).
  std::vector<Pair> pairs(2);
  pairs[0].s = Eigen::Vector2d(1.0, 0.0);
  pairs[0].y = Eigen::Vector2d(2.0, 0.0);
  pairs[1].s = Eigen::Vector2d(0.0, 1.0);
  pairs[1].y = Eigen::Vector2d(0.0, 3.0);
  const Eigen::VectorXd d = reference_direction(pairs, Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(d(0), -0.5, 1e-15);
  EXPECT_NEAR(d(1), -1.0 / 3.0, 1e-15);
}

// A pair rejected by the cautious test must leave the memory as it was, also when the memory
// is full (issue 19: the rejected s and y used to overwrite the oldest pair, which then
// entered the two-loop recursion with the old pair's 1/(s.y)). Memory 2, cautious epsilon
// 0.5. The cost is a scripted oracle: a quadratic for the first two steps (two accepted
// pairs fill the memory), then a gradient jump whose y meets the weak-Wolfe curvature
// condition but is far from parallel to s (cos(s, y) = 1/sqrt(17) < 0.5, rejected), then
// the first trial point of the next search is recorded: with stored pairs the search tries
// step 1, so that trial point minus the iterate is the direction itself.
TEST(Lbfgs, RejectedPairLeavesFullMemoryIntact) {
  LbfgsParams params;
  params.memory = 2;
  params.cautious_epsilon = 0.5;
  params.gradient_tolerance = 1e-9;
  Eigen::Matrix2d b;
  b << 2.0, 0.5, 0.5, 3.0;
  const Eigen::Vector2d centre(1.0, -2.0);
  std::vector<Eigen::VectorXd> xs, gs;  // accepted iterates x_0, x_1, ... and gradients
  std::vector<double> fs;
  Eigen::VectorXd trial_direction;
  const auto cost = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) -> double {
    const int accepted = static_cast<int>(xs.size()) - 1;  // -1: the start point
    if (accepted < 2) {  // f = 0.5 (x - c)' B (x - c)
      g = b * (x - centre);
      const double f = 0.5 * (x - centre).dot(g);
      if (accepted < 0) {
        xs.push_back(x);
        gs.push_back(g);
        fs.push_back(f);
      }
      return f;
    }
    const Eigen::VectorXd s = x - xs.back();
    const double gs_slope = gs.back().dot(s);  // < 0 along a descent direction
    if (accepted == 2) {  // curvature y.s = 2 (1 - c2) |g.s| >= (1 - c2) |g.s|: weak Wolfe
      const Eigen::Vector2d along = s.normalized();
      const Eigen::Vector2d across(-along(1), along(0));
      const double a = 2.0 * (1.0 - params.wolfe) * std::abs(gs_slope) / s.norm();
      g = gs.back() + a * along + 4.0 * a * across;
      return fs.back() + gs_slope;  // Armijo holds since c1 < 1
    }
    if (trial_direction.size() == 0) trial_direction = s;
    g.setZero();  // accepted and converged: ends the run
    return fs.back() - 1e6;
  };
  const auto observer = [&](const LbfgsStep& step) {
    xs.push_back(step.x);
    gs.push_back(step.gradient);
    fs.push_back(step.cost);
  };
  Lbfgs solver(2, params);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const LbfgsResult result = solver.minimize(cost, x, observer);
  ASSERT_EQ(result.status, LbfgsStatus::kConverged) << to_string(result.status);
  ASSERT_EQ(result.iterations, 4);
  ASSERT_EQ(trial_direction.size(), 2);

  std::vector<Pair> pairs;
  for (int k = 0; k < 3; ++k) pairs.push_back({xs[k + 1] - xs[k], gs[k + 1] - gs[k]});
  const auto cosine = [](const Pair& p) { return p.s.dot(p.y) / (p.s.norm() * p.y.norm()); };
  ASSERT_GT(cosine(pairs[0]), params.cautious_epsilon);  // the premise: two stored pairs
  ASSERT_GT(cosine(pairs[1]), params.cautious_epsilon);
  ASSERT_GT(pairs[2].s.dot(pairs[2].y), 0.0);  // a weak-Wolfe step, rejected by the cosine
  ASSERT_LT(cosine(pairs[2]), params.cautious_epsilon);
  ASSERT_GT(gs[3].norm(), 1e-3);

  const Eigen::VectorXd expected = reference_direction({pairs[0], pairs[1]}, gs[3]);
  EXPECT_NEAR(trial_direction(0), expected(0), 1e-12) << trial_direction.transpose();
  EXPECT_NEAR(trial_direction(1), expected(1), 1e-12) << trial_direction.transpose();
}

TEST(Lbfgs, NonFiniteCostStopsAtLastFinitePoint) {
  // Finite only for x_0 < 2; the unconstrained minimiser is at x_0 = 5.
  const auto cost = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = 2.0 * (x.array() - 5.0).matrix();
    if (x(0) >= 2.0) return std::numeric_limits<double>::quiet_NaN();
    return (x.array() - 5.0).square().sum();
  };
  Lbfgs solver(3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  const LbfgsResult result = solver.minimize(cost, x);
  EXPECT_EQ(result.status, LbfgsStatus::kNonFinite);
  EXPECT_LT(x(0), 2.0);
  Eigen::VectorXd g(3);
  EXPECT_DOUBLE_EQ(cost(x, g), result.cost);
  EXPECT_TRUE(std::isfinite(result.cost));

  Eigen::VectorXd bad_start = Eigen::VectorXd::Constant(3, 3.0);
  EXPECT_EQ(solver.minimize(cost, bad_start).status, LbfgsStatus::kNonFinite);
  EXPECT_EQ(bad_start, Eigen::VectorXd::Constant(3, 3.0));
}

TEST(Lbfgs, StatusesForIterationAndStallLimits) {
  LbfgsParams params;
  params.gradient_tolerance = 0.0;
  params.max_iterations = 5;
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  LbfgsResult result = Lbfgs(2, params).minimize(Rosenbrock{}, x);
  EXPECT_EQ(result.status, LbfgsStatus::kMaxIterations);
  EXPECT_EQ(result.iterations, 5);

  params.max_iterations = 0;
  params.relative_cost_tolerance = 1e-3;
  x << -1.2, 1.0;
  result = Lbfgs(2, params).minimize(Rosenbrock{}, x);
  EXPECT_EQ(result.status, LbfgsStatus::kCostStalled);

  // A linear cost has no minimiser: doubling reaches max_step and the search gives up.
  params = LbfgsParams{};
  params.max_step = 1e3;
  x.setZero();
  const auto linear = [](const Eigen::VectorXd& y, Eigen::VectorXd& g) {
    g.setConstant(-1.0);
    return -y.sum();
  };
  result = Lbfgs(2, params).minimize(linear, x);
  EXPECT_EQ(result.status, LbfgsStatus::kLineSearchFailed);
  EXPECT_TRUE(x.allFinite());
}

TEST(Lbfgs, BadParamsThrowNamingTheField) {
  const auto expect_throw = [](LbfgsParams params, const std::string& field) {
    try {
      params.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  LbfgsParams p;
  p.memory = 0; expect_throw(p, "memory"); p = {};
  p.gradient_tolerance = -1; expect_throw(p, "gradient_tolerance"); p = {};
  p.relative_cost_tolerance = -1; expect_throw(p, "relative_cost_tolerance"); p = {};
  p.relative_cost_tolerance = 1e-3; p.past = 0; expect_throw(p, "past"); p = {};
  p.max_iterations = -1; expect_throw(p, "max_iterations"); p = {};
  p.max_line_search = 0; expect_throw(p, "max_line_search"); p = {};
  p.armijo = 0; expect_throw(p, "armijo"); p = {};
  p.wolfe = 1e-5; expect_throw(p, "wolfe"); p = {};
  p.max_step = 0; expect_throw(p, "max_step"); p = {};
  p.cautious_epsilon = -1; expect_throw(p, "cautious_epsilon"); p = {};
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(Lbfgs(0), std::invalid_argument);
  p.memory = 0;
  EXPECT_THROW(Lbfgs(3, p), std::invalid_argument);
  Lbfgs solver(3);
  Eigen::VectorXd wrong(2);
  EXPECT_THROW(solver.minimize(Rosenbrock{}, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::optim
