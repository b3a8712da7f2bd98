// Adjoint gradient propagation vs central finite differences, for the snap energy and for a
// cost of sampled states that also depends on the durations explicitly.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "autotrans/planner/minco.hpp"
#include "autotrans/planner/virtual_time.hpp"
#include "minco_fixture.hpp"

namespace autotrans::planner {
namespace {

using test::Problem;

struct Partials {
  double cost;
  Eigen::MatrixX3d by_coefficients;
  Eigen::VectorXd by_durations;
};

// K = sum over pieces and sample fractions a of |p_i(a T_i)|^2 + 0.1 |p_i''(a T_i)|^2.
// dK/dc_i = sum 2 basis0 p' + 0.2 basis2 acc'; explicit dK/dT_i = sum a (2 p.v + 0.2 acc.jerk).
Partials sampled_cost(const Minco& minco) {
  constexpr double fractions[4] = {0.1, 0.35, 0.6, 0.9};
  const int pieces = minco.pieces();
  Partials out{0.0, Eigen::MatrixX3d::Zero(8 * pieces, 3), Eigen::VectorXd::Zero(pieces)};
  for (int i = 0; i < pieces; ++i) {
    for (double a : fractions) {
      const double t = a * minco.durations()(i);
      const Eigen::Vector3d p = minco.position(i, t), v = minco.velocity(i, t);
      const Eigen::Vector3d acc = minco.acceleration(i, t), jerk = minco.jerk(i, t);
      out.cost += p.squaredNorm() + 0.1 * acc.squaredNorm();
      out.by_coefficients.middleRows<8>(8 * i) +=
          2.0 * Minco::basis(0, t) * p.transpose() + 0.2 * Minco::basis(2, t) * acc.transpose();
      out.by_durations(i) += a * (2.0 * p.dot(v) + 0.2 * acc.dot(jerk));
    }
  }
  return out;
}

Partials energy_cost(const Minco& minco) {
  Partials out{minco.energy(), {}, {}};
  minco.energy_gradient_coefficients(out.by_coefficients);
  minco.energy_gradient_durations(out.by_durations);
  return out;
}

using CostFunction = std::function<Partials(const Minco&)>;

double cost_at(const Problem& p, const CostFunction& cost) { return cost(test::solved(p)).cost; }

// Central differences of K over every point coordinate and duration, compared with the
// adjoint result to 1e-6 relative to the gradient's largest entry.
void check_gradient(const Problem& p, const CostFunction& cost) {
  const int pieces = static_cast<int>(p.durations.size());
  Minco minco = test::solved(p);
  const Partials partials = cost(minco);
  Eigen::Matrix3Xd by_points;
  Eigen::VectorXd by_durations;
  minco.propagate_gradient(partials.by_coefficients, partials.by_durations, by_points,
                           by_durations);
  ASSERT_EQ(by_points.cols(), pieces - 1);
  ASSERT_EQ(by_durations.size(), pieces);

  Eigen::Matrix3Xd fd_points(3, pieces - 1);
  for (int i = 0; i + 1 < pieces; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const double h = 1e-6 * std::max(1.0, std::abs(p.points(axis, i)));
      Problem plus = p, minus = p;
      plus.points(axis, i) += h;
      minus.points(axis, i) -= h;
      fd_points(axis, i) = (cost_at(plus, cost) - cost_at(minus, cost)) / (2 * h);
    }
  }
  Eigen::VectorXd fd_durations(pieces);
  for (int i = 0; i < pieces; ++i) {
    const double h = 1e-6 * p.durations(i);
    Problem plus = p, minus = p;
    plus.durations(i) += h;
    minus.durations(i) -= h;
    fd_durations(i) = (cost_at(plus, cost) - cost_at(minus, cost)) / (2 * h);
  }
  if (pieces > 1) {
    EXPECT_LT((by_points - fd_points).lpNorm<Eigen::Infinity>(),
              1e-6 * fd_points.lpNorm<Eigen::Infinity>())
        << "points, M = " << pieces;
  }
  EXPECT_LT((by_durations - fd_durations).lpNorm<Eigen::Infinity>(),
            1e-6 * fd_durations.lpNorm<Eigen::Infinity>())
      << "durations, M = " << pieces << "\nadjoint " << by_durations.transpose() << "\nfd      "
      << fd_durations.transpose();
}

TEST(MincoGradient, EnergyMatchesFiniteDifferences) {
  for (int pieces : {1, 2, 5, 20})
    check_gradient(test::random_problem(pieces, 100u + pieces), energy_cost);
}

TEST(MincoGradient, SampledStateCostMatchesFiniteDifferences) {
  for (int pieces : {1, 2, 5, 20})
    check_gradient(test::random_problem(pieces, 200u + pieces), sampled_cost);
}

TEST(MincoGradient, WideDurationRangeMatchesFiniteDifferences) {
  Problem p = test::random_problem(8, 400u);
  for (int i = 0; i < 8; ++i) p.durations(i) = 0.2 * std::pow(15.0, i / 7.0);  // 0.2 .. 3 s
  check_gradient(p, energy_cost);
  check_gradient(p, sampled_cost);
}

// The sum of both, with the energy gradient in the durations of the propagated total,
// through the virtual-time map: dK/dtau_i = dK/dT_i T'(tau_i).
TEST(MincoGradient, VirtualTimeChainRule) {
  const Problem p = test::random_problem(5, 300u);
  Eigen::VectorXd tau(5);
  for (int i = 0; i < 5; ++i) tau(i) = virtual_from_duration(p.durations(i)) - 0.4 * (i % 2);
  const auto total = [&](const Eigen::VectorXd& virtual_times) {
    Problem q = p;
    for (int i = 0; i < 5; ++i) q.durations(i) = duration_from_virtual(virtual_times(i));
    return q;
  };
  Minco minco = test::solved(total(tau));
  const Partials e = energy_cost(minco), s = sampled_cost(minco);
  Eigen::Matrix3Xd by_points;
  Eigen::VectorXd by_durations;
  minco.propagate_gradient(e.by_coefficients + s.by_coefficients, e.by_durations + s.by_durations,
                           by_points, by_durations);
  for (int i = 0; i < 5; ++i) {
    const double by_tau = by_durations(i) * duration_derivative(tau(i));
    Eigen::VectorXd plus = tau, minus = tau;
    const double h = 1e-6;
    plus(i) += h;
    minus(i) -= h;
    const auto k = [&](const Eigen::VectorXd& t) {
      return cost_at(total(t), energy_cost) + cost_at(total(t), sampled_cost);
    };
    const double fd = (k(plus) - k(minus)) / (2 * h);
    EXPECT_NEAR(by_tau, fd, 1e-6 * std::abs(fd)) << i;
  }
}

}  // namespace
}  // namespace autotrans::planner
