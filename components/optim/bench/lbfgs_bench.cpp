// Times autotrans::optim::Lbfgs on extended Rosenbrock (smooth), Rosenbrock plus cubic
// penalties (C2, like the planner's) and plus hinge penalties (C0 kinks), and, when built
// with Debian's liblbfgs (AUTOTRANS_HAVE_LIBLBFGS), the same problems under liblbfgs's
// default More-Thuente search. Prints status, iterations, evaluations, error and time.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "autotrans/optim/lbfgs.hpp"
#include "../tests/test_functions.hpp"

#ifdef AUTOTRANS_HAVE_LIBLBFGS
#include <lbfgs.h>
#endif

namespace {

using autotrans::optim::test::Rosenbrock;

// kind 0: Rosenbrock; 1: + 100 max(0, 1.2 - x_i)^3; 2: + 10 max(0, 1.2 - x_i). The
// penalties are active at the Rosenbrock minimiser, so the solution sits on their kinks.
struct Problem {
  int kind;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
    double value = Rosenbrock{}(x, g);
    if (kind == 0) return value;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double violation = 1.2 - x(i);  // active at the Rosenbrock minimiser x = 1
      if (violation <= 0.0) continue;
      if (kind == 1) {
        value += 100.0 * violation * violation * violation;
        g(i) -= 300.0 * violation * violation;
      } else {
        value += 10.0 * violation;
        g(i) -= 10.0;
      }
    }
    return value;
  }
};

const char* kNames[3] = {"rosenbrock", "rosenbrock+cubic", "rosenbrock+hinge"};

Eigen::VectorXd start_point(int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = i % 2 == 0 ? -1.2 : 1.0;
  return x;
}

template <class Solve>
void report(const char* solver, const char* problem, int n, Solve&& solve) {
  constexpr int kRepeats = 20;
  Eigen::VectorXd x;
  const char* status = "";
  int iterations = 0, evaluations = 0;
  double cost = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < kRepeats; ++r) {
    x = start_point(n);
    solve(x, status, iterations, evaluations, cost);
  }
  const double ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
      kRepeats;
  std::printf("%-10s %-18s %5d %-28s %6d %6d %14.8e %9.3f  |x-1|_inf %.1e\n", solver, problem, n,
              status, iterations, evaluations, cost, ms, (x.array() - 1.0).abs().maxCoeff());
}

#ifdef AUTOTRANS_HAVE_LIBLBFGS
// liblbfgs is a C API: its instance pointer carries the problem and counters (adapter only).
struct LiblbfgsRun {
  const Problem* problem;
  Eigen::VectorXd x, gradient;  // preallocated copies (the cost takes Eigen vectors)
  int evaluations = 0;
  int iterations = 0;
};

lbfgsfloatval_t liblbfgs_evaluate(void* instance, const lbfgsfloatval_t* x,
                                  lbfgsfloatval_t* g, const int n, const lbfgsfloatval_t) {
  auto* run = static_cast<LiblbfgsRun*>(instance);
  ++run->evaluations;
  run->x = Eigen::Map<const Eigen::VectorXd>(x, n);
  const double value = (*run->problem)(run->x, run->gradient);
  Eigen::Map<Eigen::VectorXd>(g, n) = run->gradient;
  return value;
}

int liblbfgs_progress(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*,
                      const lbfgsfloatval_t, const lbfgsfloatval_t, const lbfgsfloatval_t,
                      const lbfgsfloatval_t, int, int k, int) {
  static_cast<LiblbfgsRun*>(instance)->iterations = k;
  return 0;
}
#endif

}  // namespace

int main() {
  std::printf("%-10s %-18s %5s %-28s %6s %6s %14s %9s\n", "solver", "problem", "n", "status",
              "iter", "evals", "cost", "ms/solve");
  for (int kind = 0; kind < 3; ++kind) {
    for (int n : {100, 1000}) {
      const Problem problem{kind};
      autotrans::optim::LbfgsParams params;
      params.gradient_tolerance = 1e-8;
      params.max_iterations = 20000;
      autotrans::optim::Lbfgs ours(n, params);
      report("autotrans", kNames[kind], n,
             [&](Eigen::VectorXd& x, const char*& status, int& it, int& ev, double& cost) {
               const auto result = ours.minimize(problem, x);
               status = autotrans::optim::to_string(result.status);
               it = result.iterations;
               ev = result.evaluations;
               cost = result.cost;
             });
#ifdef AUTOTRANS_HAVE_LIBLBFGS
      report("liblbfgs", kNames[kind], n,
             [&](Eigen::VectorXd& x, const char*& status, int& it, int& ev, double& cost) {
               lbfgs_parameter_t lp;
               lbfgs_parameter_init(&lp);
               lp.m = params.memory;
               lp.epsilon = 1e-8;  // |g|_2 <= epsilon max(1, |x|_2)
               lp.max_iterations = params.max_iterations;
               LiblbfgsRun run{&problem, Eigen::VectorXd(n), Eigen::VectorXd(n)};
               lbfgsfloatval_t fx = 0.0;
               const int code = lbfgs(n, x.data(), &fx, liblbfgs_evaluate, liblbfgs_progress,
                                      &run, &lp);
               static char buffer[32];
               std::snprintf(buffer, sizeof buffer, "%s (code %d)",
                             code == 0 ? "converged" : "stopped", code);
               status = buffer;
               it = run.iterations;
               ev = run.evaluations;
               cost = fx;
             });
#endif
    }
  }
  return 0;
}
