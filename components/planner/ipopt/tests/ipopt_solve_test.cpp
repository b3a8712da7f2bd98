// Ipopt solves: an unconstrained optimum (stationary, equal to the L-BFGS minimum of the
// same cost), a bubble constraint that bends the path around a box, chords that keep a
// thin wall from passing between two samples, a speed limit that the initial guess violates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "autotrans/optim/lbfgs.hpp"
#include "autotrans/planner/virtual_time.hpp"
#include "ipopt_scenes.hpp"
#include "minco_nlp.hpp"
#include "smooth_distance.hpp"

namespace autotrans::planner {
namespace {

using testing::kBesideLine;
using testing::room_esdf;
using testing::straight_problem;

// Limits no trajectory of these tests comes near.
constexpr FeasibilityLimits kGenerousLimits{.thrust_min = 0.0, .thrust_max = 1e3, .max_tilt = 3.0,
                                            .max_speed = 100.0, .max_acceleration = 100.0,
                                            .taut_margin = 0.0};

// J + rho sum T and its gradient with respect to (points, durations), from Minco alone.
double energy_time_cost(Minco& minco, double time_weight, const Eigen::Matrix3Xd& points,
                        const Eigen::VectorXd& durations, Eigen::Matrix3Xd& by_points,
                        Eigen::VectorXd& by_durations) {
  minco.set_parameters(points, durations);
  Eigen::MatrixX3d by_coefficients;
  minco.energy_gradient_coefficients(by_coefficients);
  minco.energy_gradient_durations(by_durations);
  minco.propagate_gradient(by_coefficients, by_durations, by_points, by_durations);
  by_durations.array() += time_weight;
  return minco.energy() + time_weight * durations.sum();
}

// The trajectory of (points, durations) at the sample times (j + 1/2) T_i / K of
// ipopt_backend.hpp: calls visit(minco, piece, t).
template <class Visit>
void for_each_sample(const IpoptProblem& problem, const Eigen::Matrix3Xd& points,
                     const Eigen::VectorXd& durations, Visit visit) {
  Minco minco;
  minco.set_conditions(problem.head, problem.tail, static_cast<int>(durations.size()));
  minco.set_parameters(points, durations);
  const int k = problem.samples_per_piece;
  for (int piece = 0; piece < durations.size(); ++piece) {
    for (int j = 0; j < k; ++j) visit(minco, piece, durations(piece) * (j + 0.5) / k);
  }
}

TEST(IpoptSolve, FreeSpaceOptimumIsStationaryAndMatchesLbfgs) {
  const auto esdf = room_esdf({});
  IpoptProblem problem = straight_problem(4, 1.0, 4, *esdf);
  problem.limits = kGenerousLimits;
  problem.head.col(1) = Eigen::Vector3d(0.5, 0.3, 0.0);
  problem.initial_points.col(1) += Eigen::Vector3d(0.0, 0.3, 0.2);
  IpoptOptions options;
  options.tolerance = 1e-10;
  const IpoptResult result = solve_with_ipopt(problem, options);
  ASSERT_TRUE(result.success) << result.status;
  EXPECT_GT(result.iterations, 0);

  // No constraint is active: every sampled constraint is at least 0.05 from its bound.
  MincoNlp nlp(problem);
  const Eigen::VectorXd x = nlp.pack(result.points, result.durations);
  Eigen::VectorXd g(nlp.constraints());
  ASSERT_TRUE(nlp.constraint_values(x.data(), g.data()));
  EXPECT_LT(g.maxCoeff(), -0.05);
  EXPECT_GT(result.durations.minCoeff(), 10.0 * problem.min_duration);

  Minco minco;
  minco.set_conditions(problem.head, problem.tail, 4);
  Eigen::Matrix3Xd by_points;
  Eigen::VectorXd by_durations;
  const double cost = energy_time_cost(minco, problem.time_weight, result.points,
                                       result.durations, by_points, by_durations);
  EXPECT_NEAR(cost, result.cost, 1e-12 * cost);
  EXPECT_LE(by_points.cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LE(by_durations.cwiseAbs().maxCoeff(), 1e-5);

  // L-BFGS on the same cost over (q, tau), T = duration_from_virtual(tau), from the
  // initial guess.
  const int interior = 9;
  Eigen::VectorXd z(interior + 4);
  z.head(interior) = Eigen::Map<const Eigen::VectorXd>(problem.initial_points.data(), interior);
  for (int i = 0; i < 4; ++i) z(interior + i) = virtual_from_duration(problem.initial_durations(i));
  Eigen::Matrix3Xd points(3, 3);
  Eigen::VectorXd durations(4);
  auto virtual_cost = [&](const Eigen::VectorXd& v, Eigen::VectorXd& gradient) {
    points = Eigen::Map<const Eigen::Matrix3Xd>(v.data(), 3, 3);
    for (int i = 0; i < 4; ++i) durations(i) = duration_from_virtual(v(interior + i));
    const double f =
        energy_time_cost(minco, problem.time_weight, points, durations, by_points, by_durations);
    gradient.head(interior) = Eigen::Map<const Eigen::VectorXd>(by_points.data(), interior);
    for (int i = 0; i < 4; ++i) {
      gradient(interior + i) = by_durations(i) * duration_derivative(v(interior + i));
    }
    return f;
  };
  optim::LbfgsParams params;
  params.gradient_tolerance = 1e-9;
  params.max_iterations = 5000;
  optim::Lbfgs lbfgs(interior + 4, params);
  const optim::LbfgsResult minimum = lbfgs.minimize(virtual_cost, z);
  EXPECT_NEAR(minimum.cost, result.cost, 1e-6 * result.cost) << optim::to_string(minimum.status);
  // All interior points are free, so the optimum is the single min-snap polynomial of the
  // optimal total time: the split of that time among the pieces is not identifiable, the
  // trajectory is. Compare the total time and positions at equal fractions of it.
  for (int i = 0; i < 4; ++i) durations(i) = duration_from_virtual(z(interior + i));
  points = Eigen::Map<const Eigen::Matrix3Xd>(z.data(), 3, 3);
  EXPECT_NEAR(durations.sum(), result.durations.sum(), 1e-4 * result.durations.sum());
  Minco ipopt_trajectory;
  ipopt_trajectory.set_conditions(problem.head, problem.tail, 4);
  ipopt_trajectory.set_parameters(result.points, result.durations);
  minco.set_parameters(points, durations);
  for (double fraction : {0.2, 0.4, 0.6, 0.8}) {
    const PieceTime a = ipopt_trajectory.locate(fraction * ipopt_trajectory.total_duration());
    const PieceTime b = minco.locate(fraction * minco.total_duration());
    EXPECT_LE((ipopt_trajectory.position(a.piece, a.local_time) -
               minco.position(b.piece, b.local_time)).norm(), 1e-3)
        << "fraction " << fraction;
  }
}

TEST(IpoptSolve, BubblesBendThePathAroundABoxBesideTheLine) {
  const auto esdf = room_esdf({kBesideLine});
  const IpoptProblem problem = straight_problem(4, 1.0, 6, *esdf);
  const FlatnessMap flatness(problem.system);
  const SmoothDistance smooth(*esdf);
  double interpolant_gap = 0.0;  // max |smooth - trilinear| at the sampled centres
  // Smallest clearance esdf - (radius + margin) over the sampled bubbles.
  auto worst_clearance = [&](const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations) {
    double worst = 1e300;
    for_each_sample(problem, points, durations, [&](const Minco& minco, int piece, double t) {
      for (const BubbleSpec& bubble : problem.bubbles) {
        const Eigen::Vector3d centre = flatness.cable_point(
            minco.position(piece, t), minco.acceleration(piece, t), bubble.cable_fraction);
        Eigen::Vector3d gradient;
        const double distance = smooth.distance(centre, gradient);
        interpolant_gap = std::max(interpolant_gap, std::abs(distance - esdf->distance(centre)));
        worst = std::min(worst, distance - bubble.radius - problem.safety_margin);
      }
    });
    return worst;
  };
  ASSERT_LT(worst_clearance(problem.initial_points, problem.initial_durations), -0.1);

  const IpoptResult result = solve_with_ipopt(problem);
  ASSERT_TRUE(result.success) << result.status;
  EXPECT_LE(result.max_violation, 1e-6);
  interpolant_gap = 0.0;
  EXPECT_GE(worst_clearance(result.points, result.durations), -1e-6);
  // The trilinear field agrees with the C1 interpolant the constraints use there. Both
  // interpolate the same centre values; per axis Catmull-Rom minus linear is
  // -u (1 - u) / 2 ((1 - u) D0 + u D1) with D the second differences of the values, which
  // vanish where the field is affine and reach 2h at a ridge of a 1-Lipschitz field, so
  // a cell crossed by one ridge differs by up to h / 4. The room's wall/floor ridge gives
  // 1.2 cm on the initial straight line itself; 2 cm = h / 5 allows that and no worse.
  EXPECT_LE(interpolant_gap, 0.02);
  // Bent away from the box (which lies at y > 2.6): the interior point beside the box
  // (x = 3) moved to y < 2.5.
  EXPECT_LT(result.points(1, 1), testing::kStart.y() - 0.05);
}

// A thin wall across the straight line, with the samples of the straight guess on either
// side of it: every sample constraint holds there (so without the chord constraints the
// straight line, the optimum of energy + time, would be Ipopt's answer, through the wall).
// The chords make the path go round the wall's end, and densely sampled the bodies keep
// clear of it.
TEST(IpoptSolve, ChordsKeepTheBodiesOutOfAThinWallBetweenSamples) {
  const scenario::AxisAlignedBox wall{Eigen::Vector3d(2.95, 0.0, 0.0), Eigen::Vector3d(3.05, 2.7, 3.0)};
  const auto esdf = room_esdf({wall});
  IpoptProblem problem = straight_problem(2, 2.0, 2, *esdf);
  problem.limits = kGenerousLimits;
  problem.bubbles = {{0.0, 0.1}, {1.0, 0.1}};  // payload and quadrotor
  MincoNlp nlp(problem);
  const Eigen::VectorXd guess = nlp.pack(problem.initial_points, problem.initial_durations);
  Eigen::VectorXd g(nlp.constraints());
  ASSERT_TRUE(nlp.constraint_values(guess.data(), g.data()));
  ASSERT_LT(g.head(nlp.sample_constraints()).maxCoeff(), -0.05);  // the samples clear the wall
  ASSERT_GT(g.tail(nlp.chords()).maxCoeff(), 0.05);                // a chord crosses it

  const IpoptResult result = solve_with_ipopt(problem);
  ASSERT_TRUE(result.success) << result.status;
  EXPECT_LE(result.max_violation, 1e-6);
  Minco minco;
  minco.set_conditions(problem.head, problem.tail, 2);
  minco.set_parameters(result.points, result.durations);
  const FlatnessMap flatness(problem.system);
  const auto wall_distance = [&](const Eigen::Vector3d& p) {  // exact, outside the box
    const Eigen::Vector3d nearest = p.cwiseMax(wall.min).cwiseMin(wall.max);
    return (p - nearest).norm();
  };
  double worst = 1e300, widest = 0.0;
  for (int piece = 0; piece < 2; ++piece) {
    for (int n = 0; n <= 1000; ++n) {
      const double t = result.durations(piece) * n / 1000.0;
      const Eigen::Vector3d position = minco.position(piece, t);
      widest = std::max(widest, position.y());
      for (const BubbleSpec& bubble : problem.bubbles) {
        const Eigen::Vector3d centre =
            flatness.cable_point(position, minco.acceleration(piece, t), bubble.cable_fraction);
        worst = std::min(worst, wall_distance(centre) - bubble.radius);
      }
    }
  }
  EXPECT_GT(worst, 0.0);  // m, no body touches the wall between samples
  EXPECT_GT(widest, wall.max.y() + 0.15);  // round the wall's end, beyond the payload's radius
}

TEST(IpoptSolve, SpeedLimitViolatedByTheGuessHoldsAtTheSolution) {
  const auto esdf = room_esdf({});
  IpoptProblem problem = straight_problem(4, 0.6, 6, *esdf);
  problem.limits = kGenerousLimits;
  problem.limits.max_speed = 1.5;
  problem.time_weight = 500.0;  // pushes towards the speed limit
  auto max_speed = [&](const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations) {
    double fastest = 0.0;
    for_each_sample(problem, points, durations, [&](const Minco& minco, int piece, double t) {
      fastest = std::max(fastest, minco.velocity(piece, t).norm());
    });
    return fastest;
  };
  ASSERT_GT(max_speed(problem.initial_points, problem.initial_durations), 2.0);

  const IpoptResult result = solve_with_ipopt(problem);
  ASSERT_TRUE(result.success) << result.status;
  EXPECT_LE(result.max_violation, 1e-6);
  const double fastest = max_speed(result.points, result.durations);
  EXPECT_LE(fastest, problem.limits.max_speed + 1e-6);
  EXPECT_GE(fastest, problem.limits.max_speed - 1e-3);  // the limit is active
}

}  // namespace
}  // namespace autotrans::planner
