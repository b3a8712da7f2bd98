// MINCO: boundary and point conditions, C^6 junctions, banded vs dense solve, minimum-snap
// optimality (KKT of the C^3-constrained QP), closed-form energy vs quadrature, sampling
// helpers, bad input.
#include "autotrans/planner/minco.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "minco_fixture.hpp"

namespace autotrans::planner {
namespace {

using test::monomial_derivative;
using test::random_problem;
using test::solved;

// Value of d^order p_i / dt^order at t from the coefficient rows, independent of Minco.
Eigen::Vector3d evaluate(const Eigen::MatrixX3d& c, int piece, int order, double t) {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  for (int j = 0; j < 8; ++j)
    value += monomial_derivative(j, order, t) * c.row(8 * piece + j).transpose();
  return value;
}

double relative_gap(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

TEST(Minco, BasisIsMonomialDerivatives) {
  for (int order = 0; order <= 8; ++order) {
    const PolynomialBasis basis = Minco::basis(order, 1.7);
    for (int j = 0; j < 8; ++j) {
      EXPECT_NEAR(basis(j), monomial_derivative(j, order, 1.7), 1e-12 * std::abs(basis(j)));
    }
  }
}

// The cost's quadrature reads every order from one table of powers; its trajectories are
// the same only if those values are the same bits as basis() (docs/benchmarks.md).
TEST(Minco, AllOrdersAtOnceEqualBasisBitForBit) {
  for (const double t : {0.0, 0.013, 0.37, 1.0, 2.9, 41.0}) {
    PolynomialBasis all[8];
    for (PolynomialBasis& b : all) b.setConstant(-1.0);  // every entry must be written
    Minco::bases(t, 8, all);
    for (int order = 0; order < 8; ++order) {
      const PolynomialBasis one = Minco::basis(order, t);
      for (int j = 0; j < 8; ++j) EXPECT_EQ(all[order](j), one(j)) << "t " << t << " order " << order << " j " << j;
    }
  }
}

TEST(Minco, MeetsBoundaryStatesAndPoints) {
  for (int pieces : {1, 2, 5, 20}) {
    const test::Problem p = random_problem(pieces, 3u + pieces);
    const Minco minco = solved(p);
    const int last = pieces - 1;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(relative_gap(minco.derivative(0, 0.0, k), p.head.col(k)), 1e-9);
      EXPECT_LT(relative_gap(minco.derivative(last, p.durations(last), k), p.tail.col(k)), 1e-9);
    }
    for (int i = 0; i < last; ++i) {
      EXPECT_LT(relative_gap(minco.position(i, p.durations(i)), p.points.col(i)), 1e-9);
    }
  }
}

TEST(Minco, JunctionsAreC6) {
  const test::Problem p = random_problem(12, 5u);
  const Minco minco = solved(p);
  for (int i = 0; i + 1 < 12; ++i) {
    for (int k = 0; k <= 6; ++k) {
      EXPECT_LT(
          relative_gap(minco.derivative(i, p.durations(i), k), minco.derivative(i + 1, 0.0, k)),
          1e-8)
          << "junction " << i << " order " << k;
    }
    // The seventh derivative is generally discontinuous (a real test of the above).
    EXPECT_GT(relative_gap(minco.derivative(i, p.durations(i), 7), minco.derivative(i + 1, 0.0, 7)),
              1e-6);
  }
}

// The same conditions assembled densely in another row order (head; per junction: point,
// continuity of orders 0..6; tail), solved by full-pivot LU.
TEST(Minco, BandedSolveEqualsDenseSolve) {
  for (int pieces : {1, 3, 10, 11}) {
    test::Problem p = random_problem(pieces, 17u + pieces);
    if (pieces == 11) {  // durations from 0.1 s to 5 s: a badly scaled system
      for (int i = 0; i < pieces; ++i) p.durations(i) = 0.1 * std::pow(50.0, i / 10.0);
    }
    const int n = 8 * pieces;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
    int row = 0;
    for (int k = 0; k < 4; ++k, ++row) {
      for (int j = 0; j < 8; ++j) a(row, j) = monomial_derivative(j, k, 0.0);
      b.row(row) = p.head.col(k).transpose();
    }
    for (int i = 0; i + 1 < pieces; ++i) {
      for (int j = 0; j < 8; ++j) a(row, 8 * i + j) = monomial_derivative(j, 0, p.durations(i));
      b.row(row++) = p.points.col(i).transpose();
      for (int k = 0; k <= 6; ++k, ++row) {
        for (int j = 0; j < 8; ++j) {
          a(row, 8 * i + j) = monomial_derivative(j, k, p.durations(i));
          a(row, 8 * (i + 1) + j) = -monomial_derivative(j, k, 0.0);
        }
      }
    }
    for (int k = 0; k < 4; ++k, ++row) {
      for (int j = 0; j < 8; ++j)
        a(row, n - 8 + j) = monomial_derivative(j, k, p.durations(pieces - 1));
      b.row(row) = p.tail.col(k).transpose();
    }
    ASSERT_EQ(row, n);
    const Eigen::MatrixXd dense = a.fullPivLu().solve(b);
    const Minco minco = solved(p);
    EXPECT_LT((minco.coefficients() - dense).lpNorm<Eigen::Infinity>(),
              1e-9 * std::max(1.0, dense.lpNorm<Eigen::Infinity>()))
        << pieces;
  }
}

// Snap Gram matrix of one piece by 4-point Gauss quadrature (exact for degree 6).
Eigen::Matrix<double, 8, 8> gauss_snap_gram(double duration) {
  Eigen::Matrix<double, 8, 8> q = Eigen::Matrix<double, 8, 8>::Zero();
  for (int g = 0; g < 4; ++g) {
    const double t = 0.5 * duration * (test::kGaussNodes[g] + 1.0);
    Eigen::Matrix<double, 8, 1> snap_basis;
    for (int j = 0; j < 8; ++j) snap_basis(j) = monomial_derivative(j, 4, t);
    q += 0.5 * duration * test::kGaussWeights[g] * snap_basis * snap_basis.transpose();
  }
  return q;
}

TEST(Minco, EnergyClosedFormEqualsQuadrature) {
  for (int pieces : {1, 4, 15}) {
    const test::Problem p = random_problem(pieces, 23u + pieces);
    const Minco minco = solved(p);
    double quadrature = 0.0;
    Eigen::MatrixX3d gradient_expected(8 * pieces, 3);
    for (int i = 0; i < pieces; ++i) {
      const auto c = minco.coefficients().middleRows<8>(8 * i);
      const Eigen::Matrix<double, 8, 8> q = gauss_snap_gram(p.durations(i));
      quadrature += (c.transpose() * q * c).trace();
      gradient_expected.middleRows<8>(8 * i) = 2.0 * q * c;
    }
    EXPECT_NEAR(minco.energy(), quadrature, 1e-9 * quadrature) << pieces;
    Eigen::MatrixX3d gradient;
    minco.energy_gradient_coefficients(gradient);
    EXPECT_LT((gradient - gradient_expected).lpNorm<Eigen::Infinity>(),
              1e-9 * gradient_expected.lpNorm<Eigen::Infinity>());
  }
}

// Minimum-snap optimality: the minimiser of sum_i c_i' Q_i c_i subject only to the head and
// tail states, the points and C^3 continuity (the actual problem; C^4..C^6 are not imposed)
// is found from its KKT system and must equal MINCO's coefficients, and its energy must
// equal MINCO's. A wrong continuity order or row in MINCO makes this fail.
TEST(Minco, EqualsKktSolutionOfTheMinimumSnapProblem) {
  for (int pieces : {2, 6}) {
    const test::Problem p = random_problem(pieces, 31u + pieces);
    const int n = 8 * pieces;
    const int constraints = 8 + 5 * (pieces - 1);
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + constraints, n + constraints);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + constraints, 3);
    for (int i = 0; i < pieces; ++i) {
      kkt.block<8, 8>(8 * i, 8 * i) = 2.0 * gauss_snap_gram(p.durations(i));
    }
    int row = n;
    const auto add_row = [&](const Eigen::RowVectorXd& e, const Eigen::RowVector3d& d) {
      kkt.block(row, 0, 1, n) = e;
      kkt.block(0, row, n, 1) = e.transpose();
      rhs.row(row++) = d;
    };
    for (int k = 0; k < 4; ++k) {
      Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(n);
      for (int j = 0; j < 8; ++j) e(j) = monomial_derivative(j, k, 0.0);
      add_row(e, p.head.col(k).transpose());
      e.setZero();
      for (int j = 0; j < 8; ++j) e(n - 8 + j) = monomial_derivative(j, k, p.durations(pieces - 1));
      add_row(e, p.tail.col(k).transpose());
    }
    for (int i = 0; i + 1 < pieces; ++i) {
      Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(n);
      for (int j = 0; j < 8; ++j) e(8 * i + j) = monomial_derivative(j, 0, p.durations(i));
      add_row(e, p.points.col(i).transpose());
      for (int k = 0; k < 4; ++k) {
        e.setZero();
        for (int j = 0; j < 8; ++j) {
          e(8 * i + j) = monomial_derivative(j, k, p.durations(i));
          e(8 * (i + 1) + j) = -monomial_derivative(j, k, 0.0);
        }
        add_row(e, Eigen::RowVector3d::Zero());
      }
    }
    ASSERT_EQ(row, n + constraints);
    const Eigen::MatrixXd optimum = kkt.fullPivLu().solve(rhs).topRows(n);
    const Minco minco = solved(p);
    EXPECT_LT((minco.coefficients() - optimum).lpNorm<Eigen::Infinity>(),
              1e-8 * optimum.lpNorm<Eigen::Infinity>())
        << pieces;
  }
}

TEST(Minco, LocateAndTotalDuration) {
  const test::Problem p = random_problem(4, 41u);
  const Minco minco = solved(p);
  EXPECT_DOUBLE_EQ(minco.total_duration(), p.durations.sum());
  const double into_third = p.durations(0) + p.durations(1) + 0.25 * p.durations(2);
  const PieceTime at = minco.locate(into_third);
  EXPECT_EQ(at.piece, 2);
  EXPECT_NEAR(at.local_time, 0.25 * p.durations(2), 1e-12);
  EXPECT_EQ(minco.locate(-1.0).piece, 0);
  EXPECT_EQ(minco.locate(-1.0).local_time, 0.0);
  const PieceTime end = minco.locate(100.0);
  EXPECT_EQ(end.piece, 3);
  EXPECT_DOUBLE_EQ(end.local_time, p.durations(3));
  EXPECT_LT(relative_gap(minco.position(0, 0.3), evaluate(minco.coefficients(), 0, 0, 0.3)), 1e-14);
  EXPECT_LT(relative_gap(minco.crackle(1, 0.3), evaluate(minco.coefficients(), 1, 5, 0.3)), 1e-13);
  EXPECT_THROW(minco.position(4, 0.0), std::out_of_range);
}

void expect_rejects(const std::function<void()>& call, const std::string& argument) {
  try {
    call();
    ADD_FAILURE() << argument << " accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(argument), std::string::npos) << error.what();
  }
}

TEST(Minco, BadInputThrowsNamingTheArgument) {
  const test::Problem p = random_problem(3, 47u);
  Minco minco;
  expect_rejects([&] { minco.set_parameters(p.points, p.durations); }, "pieces");
  expect_rejects([&] { minco.set_conditions(p.head, p.tail, 0); }, "pieces");
  BoundaryState bad = p.head;
  bad(1, 2) = NAN;
  expect_rejects([&] { minco.set_conditions(bad, p.tail, 3); }, "head");
  expect_rejects([&] { minco.set_conditions(p.head, bad, 3); }, "tail");
  minco.set_conditions(p.head, p.tail, 3);
  expect_rejects([&] { minco.set_parameters(Eigen::Matrix3Xd::Zero(3, 3), p.durations); },
                 "points");
  Eigen::Matrix3Xd points = p.points;
  points(0, 1) = INFINITY;
  expect_rejects([&] { minco.set_parameters(points, p.durations); }, "points");
  expect_rejects([&] { minco.set_parameters(p.points, Eigen::VectorXd::Ones(2)); }, "durations");
  Eigen::VectorXd durations = p.durations;
  durations(1) = 0.0;
  expect_rejects([&] { minco.set_parameters(p.points, durations); }, "durations");
  durations(1) = -1.0;
  expect_rejects([&] { minco.set_parameters(p.points, durations); }, "durations");
  durations(1) = NAN;
  expect_rejects([&] { minco.set_parameters(p.points, durations); }, "durations");
  minco.set_parameters(p.points, p.durations);
  Eigen::Matrix3Xd by_points;
  Eigen::VectorXd by_durations;
  expect_rejects(
      [&] {
        minco.propagate_gradient(Eigen::MatrixX3d::Zero(8, 3), p.durations, by_points,
                                 by_durations);
      },
      "cost_by_coefficients");
  expect_rejects(
      [&] {
        minco.propagate_gradient(Eigen::MatrixX3d::Zero(24, 3), Eigen::VectorXd::Zero(2), by_points,
                                 by_durations);
      },
      "cost_by_durations");
}

}  // namespace
}  // namespace autotrans::planner
