// The Riccati interior-point QP solver against dense references: the full KKT system
// (no bounds) and an active-set enumeration of the condensed QP (with bounds).
#include "autotrans/nmpc/riccati_qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

// The executable links the counting operator new, so a test can assert that solve()
// makes no allocation.
#include "autotrans/testing/heap_counter.hpp"

using namespace autotrans::nmpc;

namespace {

constexpr int kNx = kQpStateSize, kNu = kQpInputSize;

// A random, well-posed problem: A near identity (a discretised mechanical system),
// [Q S'; S R] positive definite.
QpProblem random_problem(int horizon, unsigned seed, double input_scale) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal(rng);
    return m;
  };
  QpProblem p(horizon);
  for (auto& st : p.stages) {
    st.dynamics_state = QpStateMatrix::Identity() + 0.05 * random(kNx, kNx);
    st.dynamics_input = 0.2 * random(kNx, kNu);
    st.dynamics_offset = 0.1 * random(kNx, 1);
    const Eigen::MatrixXd m = random(kNx + kNu, kNx + kNu);
    const Eigen::MatrixXd h = 0.1 * m * m.transpose() + 0.5 * Eigen::MatrixXd::Identity(kNx + kNu, kNx + kNu);
    st.state_hessian = h.topLeftCorner(kNx, kNx);
    st.input_hessian = h.bottomRightCorner(kNu, kNu);
    st.cross_hessian = h.bottomLeftCorner(kNu, kNx);
    st.state_gradient = random(kNx, 1);
    st.input_gradient = input_scale * random(kNu, 1);
  }
  const Eigen::MatrixXd m = random(kNx, kNx);
  p.terminal_hessian = 0.1 * m * m.transpose() + Eigen::MatrixXd::Identity(kNx, kNx);
  p.terminal_gradient = random(kNx, 1);
  p.initial_state = random(kNx, 1);
  return p;
}

// The QP in the inputs alone: x = T U + t (x_0 .. x_N stacked), cost 1/2 U'HU + g'U.
struct Condensed {
  Eigen::MatrixXd hessian, state_map;
  Eigen::VectorXd gradient, state_offset;
};

Condensed condense(const QpProblem& p) {
  const int n = p.horizon(), nx_all = kNx * (n + 1), nu_all = kNu * n;
  Condensed c;
  c.state_map = Eigen::MatrixXd::Zero(nx_all, nu_all);
  c.state_offset = Eigen::VectorXd::Zero(nx_all);
  c.state_offset.head(kNx) = p.initial_state;
  for (int k = 0; k < n; ++k) {
    const QpStage& st = p.stages[k];
    c.state_map.middleRows(kNx * (k + 1), kNx) = st.dynamics_state * c.state_map.middleRows(kNx * k, kNx);
    c.state_map.block(kNx * (k + 1), kNu * k, kNx, kNu) = st.dynamics_input;
    c.state_offset.segment(kNx * (k + 1), kNx) = st.dynamics_state * c.state_offset.segment(kNx * k, kNx) + st.dynamics_offset;
  }
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(nx_all, nx_all), r = Eigen::MatrixXd::Zero(nu_all, nu_all),
                  s = Eigen::MatrixXd::Zero(nu_all, nx_all);
  Eigen::VectorXd qv = Eigen::VectorXd::Zero(nx_all), rv(nu_all);
  for (int k = 0; k < n; ++k) {
    const QpStage& st = p.stages[k];
    if (k > 0) {
      q.block(kNx * k, kNx * k, kNx, kNx) = st.state_hessian;
      qv.segment(kNx * k, kNx) = st.state_gradient;
    }
    r.block(kNu * k, kNu * k, kNu, kNu) = st.input_hessian;
    s.block(kNu * k, kNx * k, kNu, kNx) = st.cross_hessian;
    rv.segment(kNu * k, kNu) = st.input_gradient;
  }
  q.bottomRightCorner(kNx, kNx) = p.terminal_hessian;
  qv.tail(kNx) = p.terminal_gradient;
  const Eigen::MatrixXd& t = c.state_map;
  c.hessian = t.transpose() * q * t + r + s * t + t.transpose() * s.transpose();
  c.gradient = t.transpose() * (q * c.state_offset + qv) + rv + s * c.state_offset;
  return c;
}

// Exact box-QP solution by enumerating every free/lower/upper assignment and keeping the
// one that satisfies the KKT conditions (feasible, multipliers of the right sign).
Eigen::VectorXd enumerate_active_sets(const Condensed& c, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int m = static_cast<int>(lower.size());
  int combinations = 1;
  for (int i = 0; i < m; ++i) combinations *= 3;
  for (int code = 0; code < combinations; ++code) {
    Eigen::VectorXi state(m);  // 0 free, 1 at lower, 2 at upper
    for (int i = 0, rest = code; i < m; ++i, rest /= 3) state(i) = rest % 3;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m);
    std::vector<int> free;
    for (int i = 0; i < m; ++i) {
      if (state(i) == 1) u(i) = lower(i);
      else if (state(i) == 2) u(i) = upper(i);
      else free.push_back(i);
    }
    const int f = static_cast<int>(free.size());
    if (f > 0) {
      Eigen::MatrixXd h(f, f);
      Eigen::VectorXd rhs(f);
      for (int a = 0; a < f; ++a) {
        rhs(a) = -c.gradient(free[a]);
        for (int i = 0; i < m; ++i)
          if (state(i) != 0) rhs(a) -= c.hessian(free[a], i) * u(i);
        for (int b = 0; b < f; ++b) h(a, b) = c.hessian(free[a], free[b]);
      }
      const Eigen::VectorXd uf = h.llt().solve(rhs);
      for (int a = 0; a < f; ++a) u(free[a]) = uf(a);
    }
    const Eigen::VectorXd gradient = c.hessian * u + c.gradient;
    bool kkt = true;
    for (int i = 0; i < m && kkt; ++i) {
      if (state(i) == 0) kkt = u(i) >= lower(i) - 1e-12 && u(i) <= upper(i) + 1e-12;
      else if (state(i) == 1) kkt = gradient(i) >= -1e-12;
      else kkt = gradient(i) <= 1e-12;
    }
    if (kkt) return u;
  }
  ADD_FAILURE() << "no KKT point found";
  return Eigen::VectorXd::Zero(m);
}

}  // namespace

TEST(RiccatiQp, WithoutBoundsEqualsTheDenseKktSolve) {
  const int n = 5;
  const QpProblem p = random_problem(n, 11, 1.0);
  // Dense KKT in w = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N] and multipliers of
  // x_{k+1} - A_k x_k - B_k u_k = c_k (the sign convention makes them -costates).
  const int stage = kNu + kNx, nw = stage * n, ne = kNx * n;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(nw, nw), e = Eigen::MatrixXd::Zero(ne, nw);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(nw), d(ne);
  auto u_at = [&](int k) { return stage * k; };
  auto x_at = [&](int k) { return stage * (k - 1) + kNu; };  // k >= 1
  for (int k = 0; k < n; ++k) {
    const QpStage& st = p.stages[k];
    h.block(u_at(k), u_at(k), kNu, kNu) = st.input_hessian;
    g.segment(u_at(k), kNu) = st.input_gradient;
    if (k == 0) {
      g.segment(u_at(0), kNu) += st.cross_hessian * p.initial_state;
    } else {
      h.block(x_at(k), x_at(k), kNx, kNx) = st.state_hessian;
      h.block(u_at(k), x_at(k), kNu, kNx) = st.cross_hessian;
      h.block(x_at(k), u_at(k), kNx, kNu) = st.cross_hessian.transpose();
      g.segment(x_at(k), kNx) = st.state_gradient;
      e.block(kNx * k, x_at(k), kNx, kNx) = -st.dynamics_state;
    }
    e.block(kNx * k, x_at(k + 1), kNx, kNx).setIdentity();
    e.block(kNx * k, u_at(k), kNx, kNu) = -st.dynamics_input;
    d.segment(kNx * k, kNx) = st.dynamics_offset;
    if (k == 0) d.segment(0, kNx) += st.dynamics_state * p.initial_state;
  }
  h.block(x_at(n), x_at(n), kNx, kNx) = p.terminal_hessian;
  g.segment(x_at(n), kNx) = p.terminal_gradient;
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nw + ne, nw + ne);
  kkt.topLeftCorner(nw, nw) = h;
  kkt.topRightCorner(nw, ne) = e.transpose();
  kkt.bottomLeftCorner(ne, nw) = e;
  Eigen::VectorXd rhs(nw + ne);
  rhs << -g, d;
  const Eigen::VectorXd reference = kkt.partialPivLu().solve(rhs);

  RiccatiQpSolver solver(n);
  QpSolution s(n);
  const QpResult result = solver.solve(p, s);
  EXPECT_TRUE(result.converged) << result.residual << " scale " << reference.cwiseAbs().maxCoeff();
  EXPECT_LE(result.iterations, 2);
  const double scale = reference.cwiseAbs().maxCoeff();
  double error = 0;
  for (int k = 0; k < n; ++k) {
    error = std::max(error, (s.inputs[k] - reference.segment(u_at(k), kNu)).cwiseAbs().maxCoeff());
    error = std::max(error, (s.states[k + 1] - reference.segment(x_at(k + 1), kNx)).cwiseAbs().maxCoeff());
    error = std::max(error, (s.costates[k] + reference.segment(nw + kNx * k, kNx)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(error / scale, 1e-8);
}

TEST(RiccatiQp, WithActiveBoundsEqualsActiveSetEnumeration) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const int n = 2;
    QpProblem p = random_problem(n, seed, 5.0);
    // Boxes tight enough that the unconstrained optimum violates several of them.
    const Condensed c = condense(p);
    const Eigen::VectorXd unconstrained = c.hessian.llt().solve(-c.gradient);
    Eigen::VectorXd lower(kNu * n), upper(kNu * n);
    for (int i = 0; i < kNu * n; ++i) {
      const double half_width = 0.3 * std::abs(unconstrained(i)) + 0.05;
      const double centre = (i % 2 == 0) ? 0.0 : 0.5 * unconstrained(i);
      lower(i) = centre - half_width;
      upper(i) = centre + half_width;
    }
    for (int k = 0; k < n; ++k) {
      p.stages[k].input_lower = lower.segment(kNu * k, kNu);
      p.stages[k].input_upper = upper.segment(kNu * k, kNu);
    }
    const Eigen::VectorXd reference = enumerate_active_sets(c, lower, upper);
    int active = 0;
    for (int i = 0; i < kNu * n; ++i)
      active += (std::abs(reference(i) - lower(i)) < 1e-12 || std::abs(reference(i) - upper(i)) < 1e-12);
    EXPECT_GE(active, 1) << "seed " << seed;

    RiccatiQpSolver solver(n);
    QpSolution s(n);
    const QpResult result = solver.solve(p, s);
    EXPECT_TRUE(result.converged) << "seed " << seed << " residual " << result.residual;
    for (int k = 0; k < n; ++k)
      EXPECT_LT((s.inputs[k] - reference.segment(kNu * k, kNu)).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed;
    // States follow the dynamics of the reference inputs.
    const Eigen::VectorXd states = c.state_map * reference + c.state_offset;
    EXPECT_LT((s.states[n] - states.tail(kNx)).cwiseAbs().maxCoeff(), 1e-6) << "seed " << seed;
  }
}

TEST(RiccatiQp, ReachesComplementarityAndFeasibilityAtHorizon20WithoutAllocating) {
  const int n = 20;
  QpProblem p = random_problem(n, 99, 5.0);
  for (auto& st : p.stages) {
    st.input_lower = QpInputVector::Constant(-0.2);
    st.input_upper = QpInputVector(0.3, 0.2, std::numeric_limits<double>::infinity(), 0.25);
  }
  RiccatiQpSolver solver(n);
  QpSolution s(n);
  const long before = autotrans::testing::heap_allocations();
  const QpResult result = solver.solve(p, s);
  EXPECT_EQ(autotrans::testing::heap_allocations() - before, 0);
  ASSERT_TRUE(result.converged) << result.residual << " " << result.complementarity;
  EXPECT_LT(result.iterations, 30);
  int active = 0;
  for (int k = 0; k < n; ++k) {
    const QpStage& st = p.stages[k];
    for (int i = 0; i < kNu; ++i) {
      EXPECT_GE(s.inputs[k](i), st.input_lower(i) - 1e-9);
      EXPECT_LE(s.inputs[k](i), st.input_upper(i) + 1e-9);
      EXPECT_GE(s.lower_multipliers[k](i), 0);
      EXPECT_GE(s.upper_multipliers[k](i), 0);
      EXPECT_LT(s.lower_multipliers[k](i) * (s.inputs[k](i) - st.input_lower(i)), 1e-8);
      if (std::isfinite(st.input_upper(i)))
        EXPECT_LT(s.upper_multipliers[k](i) * (st.input_upper(i) - s.inputs[k](i)), 1e-8);
      else
        EXPECT_EQ(s.upper_multipliers[k](i), 0);
      active += s.lower_multipliers[k](i) > 1e-6 || s.upper_multipliers[k](i) > 1e-6;
    }
    // Dynamics and stationarity in u_k hold.
    EXPECT_LT((st.dynamics_state * s.states[k] + st.dynamics_input * s.inputs[k] + st.dynamics_offset - s.states[k + 1])
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    const QpInputVector stationarity = st.input_hessian * s.inputs[k] + st.cross_hessian * s.states[k] +
                                       st.input_gradient + st.dynamics_input.transpose() * s.costates[k] -
                                       s.lower_multipliers[k] + s.upper_multipliers[k];
    EXPECT_LT(stationarity.cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_GE(active, 5);
}

TEST(RiccatiQp, RejectsMismatchedHorizonAndBadSettings) {
  RiccatiQpSolver solver(3);
  QpProblem p(4);
  QpSolution s(4);
  EXPECT_THROW(solver.solve(p, s), std::invalid_argument);
  QpSettings bad;
  bad.tolerance = 0;
  EXPECT_THROW(RiccatiQpSolver(3, bad), std::invalid_argument);
}

TEST(RiccatiQp, ReportsAnIndefiniteInputHessian) {
  QpProblem p = random_problem(3, 5, 1.0);
  p.stages[1].input_hessian = -10 * QpInputMatrix::Identity();
  RiccatiQpSolver solver(3);
  QpSolution s(3);
  const QpResult result = solver.solve(p, s);
  EXPECT_TRUE(result.factorization_failed);
  EXPECT_FALSE(result.converged);
}
