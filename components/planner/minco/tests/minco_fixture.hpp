#pragma once
// Random, reproducible MINCO problems and an independent monomial-derivative helper.
#include <Eigen/Core>

#include <random>

#include "autotrans/planner/minco.hpp"

namespace autotrans::planner::test {

struct Problem {
  BoundaryState head, tail;
  Eigen::Matrix3Xd points;
  Eigen::VectorXd durations;
};

// Points on a wandering path a few metres apart, durations in [0.4, 2.0] s.
inline Problem random_problem(int pieces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random3 = [&] { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
  Problem p;
  p.head.col(0) = random3();
  p.tail.col(0) = p.head.col(0) + Eigen::Vector3d(2.0 * pieces, 0.0, 0.0) + random3();
  for (int k = 1; k < 4; ++k) {
    p.head.col(k) = random3();
    p.tail.col(k) = random3();
  }
  p.points.resize(3, pieces - 1);
  for (int i = 0; i + 1 < pieces; ++i) {
    p.points.col(i) = p.head.col(0) + Eigen::Vector3d(2.0 * (i + 1), 0.0, 0.0) + random3();
  }
  p.durations.resize(pieces);
  for (int i = 0; i < pieces; ++i) p.durations(i) = 1.2 + 0.8 * unit(rng);
  return p;
}

inline Minco solved(const Problem& p) {
  Minco minco;
  minco.set_conditions(p.head, p.tail, static_cast<int>(p.durations.size()));
  minco.set_parameters(p.points, p.durations);
  return minco;
}

// d^order/dt^order t^power, written independently of Minco::basis.
inline double monomial_derivative(int power, int order, double t) {
  if (order > power) return 0.0;
  double value = 1.0;
  for (int j = 0; j < order; ++j) value *= power - j;
  for (int j = 0; j < power - order; ++j) value *= t;
  return value;
}

// 4-point Gauss-Legendre nodes and weights on [-1, 1] (exact to degree 7).
constexpr double kGaussNodes[4] = {-0.8611363115940526, -0.3399810435848563,
                                   0.3399810435848563, 0.8611363115940526};
constexpr double kGaussWeights[4] = {0.3478548451374538, 0.6521451548625461,
                                     0.6521451548625461, 0.3478548451374538};

}  // namespace autotrans::planner::test
