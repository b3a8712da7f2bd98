// The TNLP's reported objective gradient and constraint Jacobian against central
// finite differences of its own eval_f / eval_g, and its constraint values against an
// independent evaluation from Minco, FlatnessMap and the Esdf.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "ipopt_scenes.hpp"
#include "ipopt_tnlp.hpp"
#include "smooth_distance.hpp"

namespace autotrans::planner {
namespace {

using testing::kBesideLine;
using testing::room_esdf;
using testing::straight_problem;

// A generic point: curved interior points, unequal durations, moving head state.
IpoptProblem generic_problem(const Esdf& esdf) {
  IpoptProblem problem = straight_problem(3, 1.1, 3, esdf);
  problem.head.col(1) = Eigen::Vector3d(0.4, -0.2, 0.1);
  problem.head.col(2) = Eigen::Vector3d(0.3, 0.5, -0.4);
  problem.head.col(3) = Eigen::Vector3d(-0.2, 0.1, 0.6);
  problem.initial_points.col(0) += Eigen::Vector3d(0.13, -0.21, 0.17);
  problem.initial_points.col(1) += Eigen::Vector3d(-0.11, -0.07, -0.09);
  problem.initial_durations << 0.9, 1.3, 1.05;
  return problem;
}

// The C1 interpolant is not 1-Lipschitz, which the chord constraints' argument would need
// (ipopt_backend.hpp): between random point pairs near the solids its slope exceeds 1 but
// stays within 1 + sqrt(3) * 1.5 * 1.25^2 (neighbouring voxel values differ by at most h; a
// Catmull-Rom slope is at most 1.5 times that difference over h, and the other two axes'
// weights have absolute sums <= 1.25), and it exceeds the exact distance by at most
// ((sqrt(3) - 1/2) 1.25^3 + 2.15) h (the header's bound, for resolved geometry).
TEST(IpoptDerivatives, SmoothDistanceSlopeAndOverestimateWithinBounds) {
  const scenario::World world = testing::room_world({kBesideLine});
  const auto esdf = room_esdf({kBesideLine});
  const SmoothDistance smooth(*esdf);
  const double h = esdf->resolution();
  const double slope_bound = 1.0 + std::sqrt(3.0) * 1.5 * 1.25 * 1.25;
  const double overestimate_bound = ((std::sqrt(3.0) - 0.5) * 1.25 * 1.25 * 1.25 + 2.15) * h;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> x(0.0, 6.0), y(0.0, 5.0), z(0.0, 3.0), unit(-1.0, 1.0);
  double steepest = 0.0, overestimate = -1e300;
  Eigen::Vector3d unused;
  int pairs = 0;
  while (pairs < 20000) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const double sd = world.signed_distance(p);
    if (std::abs(sd) > 0.5) continue;  // where clearance is decided
    const double length = (pairs % 3 == 0) ? 1e-4 : (pairs % 3 == 1) ? 0.05 : 0.5;
    const Eigen::Vector3d q = p + length * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const double separation = (p - q).norm();
    if (separation == 0.0) continue;
    const double at_p = smooth.distance(p, unused);
    steepest = std::max(steepest, std::abs(at_p - smooth.distance(q, unused)) / separation);
    overestimate = std::max(overestimate, at_p - sd);
    ++pairs;
  }
  EXPECT_GT(steepest, 1.0);
  EXPECT_LE(steepest, slope_bound);
  EXPECT_LE(overestimate, overestimate_bound);
  std::printf("SmoothDistance: steepest slope %.4f (bound %.4f), largest d - sd %.4f m "
              "(bound %.4f m)\n", steepest, slope_bound, overestimate, overestimate_bound);
}

// The C1 interpolant: voxel values at the centres, gradient vs central differences, close
// to the trilinear Esdf::distance.
TEST(IpoptDerivatives, SmoothDistanceInterpolatesTheVoxelValues) {
  const auto esdf = room_esdf({kBesideLine});
  const SmoothDistance smooth(*esdf);
  Eigen::Vector3d gradient;
  for (int i = 20; i < 40; i += 3) {
    for (int j = 18; j < 30; j += 2) {
      EXPECT_NEAR(smooth.distance(esdf->voxel_center(i, j, 12), gradient),
                  esdf->voxel_value(i, j, 12), 1e-12);
    }
  }
  double gap = 0.0;
  for (int n = 0; n < 200; ++n) {
    // Deterministic scattered points around the box, off the voxel faces.
    const Eigen::Vector3d p(2.3 + 0.0071 * n, 2.0 + 0.0063 * ((n * 37) % 200), 0.4 + 0.011 * n);
    const double value = smooth.distance(p, gradient);
    gap = std::max(gap, std::abs(value - esdf->distance(p)));
    for (int axis = 0; axis < 3; ++axis) {
      const double h = 1e-6;
      Eigen::Vector3d plus = p, minus = p, unused;
      plus(axis) += h;
      minus(axis) -= h;
      const double numeric =
          (smooth.distance(plus, unused) - smooth.distance(minus, unused)) / (2.0 * h);
      EXPECT_NEAR(gradient(axis), numeric, 1e-6) << "point " << n << " axis " << axis;
    }
  }
  EXPECT_LE(gap, 0.02);  // m, at resolution 0.1 m
}

struct Evaluation {
  Ipopt::Index n, m;
};

Evaluation sizes(MincoTnlp& tnlp) {
  Ipopt::Index n, m, nnz_jac, nnz_h;
  Ipopt::TNLP::IndexStyleEnum style;
  EXPECT_TRUE(tnlp.get_nlp_info(n, m, nnz_jac, nnz_h, style));
  EXPECT_EQ(nnz_jac, n * m);
  return {n, m};
}

Eigen::VectorXd start_point(MincoTnlp& tnlp, Ipopt::Index n) {
  Eigen::VectorXd x(n);
  EXPECT_TRUE(tnlp.get_starting_point(n, true, x.data(), false, nullptr, nullptr, 0, false,
                                      nullptr));
  return x;
}

TEST(IpoptDerivatives, ObjectiveGradientMatchesCentralDifferences) {
  const auto esdf = room_esdf({kBesideLine});
  MincoTnlp tnlp(generic_problem(*esdf));
  const auto [n, m] = sizes(tnlp);
  const Eigen::VectorXd x = start_point(tnlp, n);
  Eigen::VectorXd gradient(n);
  ASSERT_TRUE(tnlp.eval_grad_f(n, x.data(), true, gradient.data()));
  const double scale = std::max(1.0, gradient.cwiseAbs().maxCoeff());
  for (int k = 0; k < n; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    Eigen::VectorXd plus = x, minus = x;
    plus(k) += h;
    minus(k) -= h;
    double f_plus = 0.0, f_minus = 0.0;
    ASSERT_TRUE(tnlp.eval_f(n, plus.data(), true, f_plus));
    ASSERT_TRUE(tnlp.eval_f(n, minus.data(), true, f_minus));
    EXPECT_NEAR(gradient(k), (f_plus - f_minus) / (2.0 * h), 1e-6 * scale) << "variable " << k;
  }
}

TEST(IpoptDerivatives, ConstraintJacobianMatchesCentralDifferences) {
  const auto esdf = room_esdf({kBesideLine});
  MincoTnlp tnlp(generic_problem(*esdf));
  const auto [n, m] = sizes(tnlp);
  // 9 samples of 6 limits and 2 bubbles, then 8 chords per bubble.
  ASSERT_EQ(m, 3 * 3 * (MincoNlp::kLimitConstraints + 2) + (3 * 3 - 1) * 2);
  const Eigen::VectorXd x = start_point(tnlp, n);

  std::vector<Ipopt::Index> rows(static_cast<std::size_t>(n * m)), cols(rows.size());
  ASSERT_TRUE(tnlp.eval_jac_g(n, x.data(), true, m, n * m, rows.data(), cols.data(), nullptr));
  for (int r = 0; r < m; ++r) {
    for (int k = 0; k < n; ++k) {
      ASSERT_EQ(rows[static_cast<std::size_t>(r * n + k)], r);
      ASSERT_EQ(cols[static_cast<std::size_t>(r * n + k)], k);
    }
  }
  std::vector<double> values(rows.size());
  ASSERT_TRUE(tnlp.eval_jac_g(n, x.data(), true, m, n * m, nullptr, nullptr, values.data()));
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      jacobian(values.data(), m, n);

  Eigen::MatrixXd numeric(m, n);
  Eigen::VectorXd g_plus(m), g_minus(m);
  for (int k = 0; k < n; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    Eigen::VectorXd plus = x, minus = x;
    plus(k) += h;
    minus(k) -= h;
    ASSERT_TRUE(tnlp.eval_g(n, plus.data(), true, m, g_plus.data()));
    ASSERT_TRUE(tnlp.eval_g(n, minus.data(), true, m, g_minus.data()));
    numeric.col(k) = (g_plus - g_minus) / (2.0 * h);
  }
  int nonzero_rows = 0;
  for (int r = 0; r < m; ++r) {
    const double scale = std::max(1.0, jacobian.row(r).cwiseAbs().maxCoeff());
    const double error = (jacobian.row(r) - numeric.row(r)).cwiseAbs().maxCoeff();
    EXPECT_LE(error, 1e-6 * scale) << "constraint " << r;
    if (jacobian.row(r).cwiseAbs().maxCoeff() > 1e-3) ++nonzero_rows;
  }
  EXPECT_EQ(nonzero_rows, m);  // every constraint depends on the variables
}

TEST(IpoptDerivatives, ConstraintValuesMatchIndependentEvaluation) {
  const auto esdf = room_esdf({kBesideLine});
  const IpoptProblem problem = generic_problem(*esdf);
  MincoTnlp tnlp(problem);
  const auto [n, m] = sizes(tnlp);
  const Eigen::VectorXd x = start_point(tnlp, n);
  Eigen::VectorXd g(m);
  ASSERT_TRUE(tnlp.eval_g(n, x.data(), true, m, g.data()));

  Minco minco;
  minco.set_conditions(problem.head, problem.tail, 3);
  minco.set_parameters(problem.initial_points, problem.initial_durations);
  const FlatnessMap flatness(problem.system);
  const SmoothDistance smooth(*esdf);
  const FeasibilityLimits& limits = problem.limits;
  const int per_sample = MincoNlp::kLimitConstraints + 2;
  std::vector<Eigen::Vector3d> centres;  // sample k, bubble b at 2 k + b
  std::vector<double> distances;
  for (int piece = 0; piece < 3; ++piece) {
    for (int j = 0; j < 3; ++j) {
      const double t = problem.initial_durations(piece) * (j + 0.5) / 3.0;
      const Eigen::Vector3d p = minco.position(piece, t), v = minco.velocity(piece, t);
      const Eigen::Vector3d a = minco.acceleration(piece, t);
      const Eigen::Vector3d thrust =
          flatness.thrust_vector(a, minco.jerk(piece, t), minco.snap(piece, t));
      const double* c = g.data() + (piece * 3 + j) * per_sample;
      EXPECT_NEAR(c[0], thrust.norm() - limits.thrust_max, 1e-9);
      EXPECT_NEAR(c[1], limits.thrust_min - thrust.norm(), 1e-9);
      EXPECT_NEAR(c[2], std::cos(limits.max_tilt) - thrust.z() / thrust.norm(), 1e-9);
      EXPECT_NEAR(c[3], v.squaredNorm() - limits.max_speed * limits.max_speed, 1e-9);
      EXPECT_NEAR(c[4], a.squaredNorm() - limits.max_acceleration * limits.max_acceleration,
                  1e-9);
      EXPECT_NEAR(c[5], -9.81 + limits.taut_margin - a.z(), 1e-9);
      for (int b = 0; b < 2; ++b) {
        const BubbleSpec& bubble = problem.bubbles[static_cast<std::size_t>(b)];
        const Eigen::Vector3d centre = flatness.cable_point(p, a, bubble.cable_fraction);
        Eigen::Vector3d gradient;
        EXPECT_NEAR(c[6 + b],
                    bubble.radius + problem.safety_margin - smooth.distance(centre, gradient),
                    1e-9);
        centres.push_back(centre);
        distances.push_back(smooth.distance(centre, gradient));
      }
    }
  }
  // Chords: the sphere swept along the straight chord between consecutive samples touches no
  // solid when (d_k + d_k+1 - |c_k+1 - c_k|) / 2 >= radius, for a 1-Lipschitz field
  // (ipopt_backend.hpp: what holds for the interpolated one).
  const double* chord = g.data() + 9 * per_sample;
  for (int k = 0; k < 8; ++k) {
    for (int b = 0; b < 2; ++b) {
      const BubbleSpec& bubble = problem.bubbles[static_cast<std::size_t>(b)];
      const std::size_t here = static_cast<std::size_t>(2 * k + b), next = here + 2;
      const double length = (centres[next] - centres[here]).norm();
      EXPECT_NEAR(chord[2 * k + b],
                  bubble.radius - 0.5 * (distances[here] + distances[next] - length),
                  1e-6)  // the length is read as sqrt(length^2 + (1e-4 m)^2): ~1e-8 m here
          << "chord " << k << " bubble " << b;
    }
  }
}

}  // namespace
}  // namespace autotrans::planner
