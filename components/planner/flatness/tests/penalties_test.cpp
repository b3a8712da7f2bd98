// Smoothed L1 penalty and the per-sample feasibility penalties: zero inside the
// limits, the documented value outside, C1/C2 continuity, gradients vs finite
// differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "autotrans/planner/penalties.hpp"
#include "random_trajectory.hpp"

namespace autotrans::planner {
namespace {

using testing::RandomTrajectory;

constexpr double kMu = 0.3;

double second_derivative(double x) {  // of phi, by central differences of phi'
  const double h = 1e-6;
  return (smoothed_l1(x + h, kMu).derivative - smoothed_l1(x - h, kMu).derivative) / (2.0 * h);
}

TEST(SmoothedL1, MatchesClosedFormPieces) {
  EXPECT_EQ(smoothed_l1(-1.0, kMu).value, 0.0);
  EXPECT_EQ(smoothed_l1(0.0, kMu).derivative, 0.0);
  EXPECT_NEAR(smoothed_l1(2.0, kMu).value, 2.0 - 0.15, 1e-15);
  EXPECT_EQ(smoothed_l1(2.0, kMu).derivative, 1.0);
  const double x = 0.1;
  EXPECT_NEAR(smoothed_l1(x, kMu).value, std::pow(x, 3) / (kMu * kMu) - std::pow(x, 4) / (2 * std::pow(kMu, 3)),
              1e-15);
  EXPECT_NEAR(smoothed_l1(x, kMu).derivative, 3 * x * x / (kMu * kMu) - 2 * std::pow(x, 3) / std::pow(kMu, 3),
              1e-15);
}

TEST(SmoothedL1, DerivativeMatchesFiniteDifferences) {
  for (double x = -0.2; x <= 0.8; x += 0.0137) {
    const double h = 1e-6;
    const double numeric = (smoothed_l1(x + h, kMu).value - smoothed_l1(x - h, kMu).value) / (2 * h);
    EXPECT_NEAR(numeric, smoothed_l1(x, kMu).derivative, 1e-8) << "x " << x;
  }
}

TEST(SmoothedL1, IsTwiceContinuouslyDifferentiableAtTheSwitchPoints) {
  const double eps = 1e-7;
  for (double knot : {0.0, kMu}) {
    const SmoothedL1 left = smoothed_l1(knot - eps, kMu);
    const SmoothedL1 right = smoothed_l1(knot + eps, kMu);
    EXPECT_NEAR(left.value, right.value, 3 * eps) << "C0 at " << knot;
    EXPECT_NEAR(left.derivative, right.derivative, 1e-6) << "C1 at " << knot;
    // phi'' is 0 on both sides of each knot (6x/mu^2 - 6x^2/mu^3 vanishes at 0 and mu).
    EXPECT_NEAR(second_derivative(knot - 1e-4), second_derivative(knot + 1e-4), 1e-2) << "C2 at " << knot;
    EXPECT_NEAR(second_derivative(knot + (knot == 0.0 ? 1e-4 : -1e-4)), 0.0, 1e-2);
  }
  // The interior curvature is genuinely nonzero (so the C2 check above is meaningful).
  EXPECT_NEAR(second_derivative(0.5 * kMu), 1.5 / kMu, 1e-5);
}

TEST(FeasibilityLimits, ValidateNamesTheField) {
  FeasibilityLimits limits;
  EXPECT_NO_THROW(limits.validate());
  limits.thrust_max = 0.2;
  try {
    limits.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("thrust_max"), std::string::npos) << e.what();
  }
  FeasibilityWeights weights;
  EXPECT_NO_THROW(weights.validate());
  weights.tilt.smoothing = 0.0;
  try {
    weights.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tilt.smoothing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FeasibilityPenalty(SystemParams{}, FeasibilityLimits{}, weights), std::invalid_argument);
}

class FeasibilityPenaltyTest : public ::testing::Test {
 protected:
  SystemParams params;
  FeasibilityLimits limits;
  FeasibilityWeights weights;
  FeasibilityPenaltyTest() {
    weights.thrust.weight = 2.0;
    weights.tilt.weight = 30.0;
    weights.speed.weight = 3.0;
    weights.acceleration.weight = 0.5;
    weights.cable_taut.weight = 4.0;
  }
  FeasibilityPenalty penalty() const { return FeasibilityPenalty(params, limits, weights); }
};

TEST_F(FeasibilityPenaltyTest, ZeroInsideTheLimits) {
  const FeasibilityPenalty p = penalty();
  int checked = 0;
  for (int seed = 0; seed < 100; ++seed) {
    const RandomTrajectory trajectory(seed, 1.0);  // |v|, |a| <= e < limits; thrust near hover
    for (double t : {0.2, 0.5, 0.8}) {
      const PayloadDerivatives d = trajectory.sample(t);
      Eigen::Vector3d gv = Eigen::Vector3d::Zero(), ga = gv, gj = gv, gs = gv;
      EXPECT_EQ(p.evaluate(d, gv, ga, gj, gs), 0.0);
      EXPECT_EQ(gv.norm() + ga.norm() + gj.norm() + gs.norm(), 0.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 300);
}

TEST_F(FeasibilityPenaltyTest, EachTermHasTheDocumentedValueOutsideItsLimit) {
  const FeasibilityPenalty p = penalty();
  const double g = params.gravity;
  PayloadDerivatives d;

  d.velocity = Eigen::Vector3d(0.0, 3.5, 0.0);  // 0.5 m/s too fast
  FeasibilityTerms terms = p.terms(d);
  EXPECT_NEAR(terms.speed, 3.0 * (0.5 - 0.5 * weights.speed.smoothing), 1e-12);
  EXPECT_NEAR(terms.total(), terms.speed, 1e-15);

  d = PayloadDerivatives{};
  d.acceleration = Eigen::Vector3d(5.0, 0.0, 0.0);  // 1 m/s^2 over a_max, tilt 27 deg: fine
  terms = p.terms(d);
  EXPECT_NEAR(terms.acceleration, 0.5 * (1.0 - 0.5 * weights.acceleration.smoothing), 1e-12);
  EXPECT_NEAR(terms.total(), terms.acceleration, 1e-15);

  d = PayloadDerivatives{};
  d.acceleration = Eigen::Vector3d(20.0, 0.0, 0.0);  // tilt atan(20/9.81) = 63.9 deg
  terms = p.terms(d);
  const double cos_tilt = g / std::hypot(20.0, g);
  EXPECT_NEAR(terms.tilt, 30.0 * (0.5 - cos_tilt - 0.5 * weights.tilt.smoothing), 1e-12);
  EXPECT_EQ(terms.thrust, 0.0);  // |F| = 1.433 * 22.3 = 31.9 N

  d = PayloadDerivatives{};
  d.acceleration = Eigen::Vector3d(0.0, 0.0, 20.0);  // |F| = 1.433 * 29.81 = 42.7 N
  terms = p.terms(d);
  const double thrust = (params.quadrotor_mass + params.payload_mass) * (20.0 + g);
  EXPECT_NEAR(terms.thrust, 2.0 * (thrust - 40.0 - 0.5 * weights.thrust.smoothing), 1e-12);
  EXPECT_EQ(terms.tilt + terms.cable_taut, 0.0);

  d = PayloadDerivatives{};
  d.acceleration = Eigen::Vector3d(0.0, 0.0, -g + 0.2);  // cable nearly slack, |F| = 0.29 N
  terms = p.terms(d);
  EXPECT_NEAR(terms.cable_taut, 4.0 * (0.3 - 0.5 * weights.cable_taut.smoothing), 1e-12);
  const double weak_thrust = (params.quadrotor_mass + params.payload_mass) * 0.2;
  EXPECT_NEAR(terms.thrust, 2.0 * (0.5 - weak_thrust - 0.5 * weights.thrust.smoothing), 1e-12);
}

TEST_F(FeasibilityPenaltyTest, GradientMatchesFiniteDifferencesOutsideTheLimits) {
  const FeasibilityPenalty p = penalty();
  int active = 0;
  for (int seed = 0; seed < 300; ++seed) {
    PayloadDerivatives d = RandomTrajectory(seed, 5.0).sample(0.3 + 0.4 * (seed % 2));
    // Push some samples toward the slack-cable and thrust-lower limits.
    if (seed % 5 == 0) d.acceleration.z() = -params.gravity + 0.3 + 0.1 * (seed % 7);
    if ((d.acceleration + Eigen::Vector3d(0, 0, params.gravity)).norm() < 0.2) continue;
    Eigen::Vector3d grads[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    const double value = p.evaluate(d, grads[0], grads[1], grads[2], grads[3]);
    if (value > 0.0) ++active;
    Eigen::Vector3d* fields[4] = {&d.velocity, &d.acceleration, &d.jerk, &d.snap};
    double scale = 1e-3;
    for (const auto& g : grads) scale = std::max(scale, g.lpNorm<Eigen::Infinity>());
    for (int block = 0; block < 4; ++block) {
      for (int axis = 0; axis < 3; ++axis) {
        const double h = 1e-6;
        const double original = (*fields[block])(axis);
        (*fields[block])(axis) = original + h;
        const double plus = p.terms(d).total();
        (*fields[block])(axis) = original - h;
        const double minus = p.terms(d).total();
        (*fields[block])(axis) = original;
        const double numeric = (plus - minus) / (2 * h);
        EXPECT_LE(std::abs(numeric - grads[block](axis)), 1e-6 * scale)
            << "seed " << seed << " block " << block << " axis " << axis << " numeric " << numeric
            << " analytic " << grads[block](axis);
      }
    }
  }
  EXPECT_GT(active, 150);  // most samples of this scale violate something
}

TEST_F(FeasibilityPenaltyTest, EvaluateAccumulatesAndAgreesWithTerms) {
  const FeasibilityPenalty p = penalty();
  const PayloadDerivatives d = RandomTrajectory(11, 6.0).sample(0.5);
  Eigen::Vector3d fv = Eigen::Vector3d::Zero(), fa = fv, fj = fv, fs = fv;
  const double value = p.evaluate(d, fv, fa, fj, fs);
  EXPECT_GT(value, 0.0);
  EXPECT_NEAR(value, p.terms(d).total(), 1e-14);
  const Eigen::Vector3d ones = Eigen::Vector3d::Ones();
  Eigen::Vector3d v = ones, a = ones, j = ones, s = ones;
  p.evaluate(d, v, a, j, s);
  EXPECT_NEAR((v - ones - fv).norm() + (a - ones - fa).norm() + (j - ones - fj).norm() +
                  (s - ones - fs).norm(),
              0.0, 1e-12);
}

}  // namespace
}  // namespace autotrans::planner
