#pragma once
// Limited-memory BFGS (Nocedal, "Updating quasi-Newton matrices with limited storage",
// 1980; two-loop recursion) with the Lewis-Overton weak-Wolfe line search (Lewis & Overton,
// "Nonsmooth optimization via quasi-Newton methods", Math. Program. 2013, Sec. 4.2:
// bracketing by doubling until the step is too long, then bisection).
//
// Minimises a scalar cost f(x), x in R^n, given a callback that returns f and writes its
// gradient. The weak-Wolfe search never interpolates, so it copes with costs whose gradient
// jumps (hinge and cubic penalties of the planner), where a More-Thuente search stalls.
//
// Units: whatever the caller's cost uses; step lengths are multiples of the search
// direction. No allocation happens inside minimize(): every buffer is sized by the
// constructor (the cost callback itself must not allocate if the caller needs that).
//
// Accuracy limit: the Armijo test compares cost values, so near a minimum with value f* the
// search can resolve |x - x*| only down to about sqrt(eps |f*| / lambda_min); a gradient
// tolerance tighter than that ends in kLineSearchFailed (x still the best point found).
// At a minimiser on a kink (e.g. where a hinge penalty switches on) the gradient does not
// vanish, so the gradient test is never met either: the run ends with kLineSearchFailed
// once bisection collapses; set relative_cost_tolerance to stop earlier on such costs.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace autotrans::optim {

struct LbfgsParams {
  // Number of correction pairs (s, y) kept for the inverse-Hessian approximation; > 0.
  int memory = 8;
  // Converged when |g|_inf <= gradient_tolerance * max(1, |x|_inf); >= 0.
  double gradient_tolerance = 1e-6;
  // Stalled when (f_{k-past} - f_k) / max(1, |f_k|) < relative_cost_tolerance; >= 0, 0: off.
  double relative_cost_tolerance = 0.0;
  // Iteration lag for the stall test above; > 0 when relative_cost_tolerance > 0.
  int past = 3;
  // Accepted iterations before stopping with kMaxIterations; >= 0, 0: unbounded.
  int max_iterations = 0;
  // Cost evaluations per line search before kLineSearchFailed; > 0.
  int max_line_search = 64;
  // Sufficient decrease (Armijo) c1: f(x + t d) <= f(x) + c1 t g(x).d; 0 < c1 < c2.
  double armijo = 1e-4;
  // Weak curvature c2: g(x + t d).d >= c2 g(x).d; c1 < c2 < 1.
  double wolfe = 0.9;
  // Largest step length t tried by the line search; > 0.
  double max_step = 1e20;
  // Cautious update: a pair (s, y) is stored only if s.y > cautious_epsilon |s| |y| and
  // s.y > 0 (cosine of s and y above the threshold; simplified from Li & Fukushima 2001,
  // whose test is s.y >= eps |g|^a |s|^2); a skipped pair leaves the memory unchanged.
  // Pairs come only from steps accepted by the weak-Wolfe search (a failed search ends the
  // run), whose curvature condition gives s.y >= (1 - c2) |g.s| > 0 at the accepted point
  // even when the gradient jumps (kinks of hinge penalties), so positive definiteness holds
  // without this test in exact arithmetic. The test rejects pairs of small curvature
  // relative to |s| |y| (y nearly orthogonal to s, e.g. a gradient jump across a kink),
  // which make the update ill-conditioned, and s.y <= 0 from rounding when the step is
  // at rounding level; >= 0 (the default 1e-12 acts as the rounding guard only).
  double cautious_epsilon = 1e-12;

  // Throws std::invalid_argument naming the first offending field.
  void validate() const;
};

enum class LbfgsStatus {
  kConverged,        // gradient test met
  kCostStalled,      // relative decrease over `past` iterations below the tolerance
  kMaxIterations,    // max_iterations accepted steps done
  kLineSearchFailed, // no weak-Wolfe step in max_line_search trials or bracket collapsed
  kNonFinite,        // the cost or its gradient was NaN/inf at a trial point
};
const char* to_string(LbfgsStatus status);

struct LbfgsResult {
  LbfgsStatus status;
  int iterations;   // accepted steps
  int evaluations;  // cost calls, including the one at the start point
  double cost;      // cost at the returned x
};

// What an observer sees after every accepted step (references valid during the call).
struct LbfgsStep {
  int iteration;           // 1 for the first accepted step
  double step;             // accepted step length t
  double previous_cost;    // f(x_k)
  double cost;             // f(x_k + t d)
  double previous_slope;   // g(x_k).d  (< 0)
  double slope;            // g(x_k + t d).d
  const Eigen::VectorXd& x;
  const Eigen::VectorXd& gradient;
};

struct NoLbfgsObserver {
  void operator()(const LbfgsStep&) const {}
};

class Lbfgs {
 public:
  // Throws std::invalid_argument on dimension <= 0 ("dimension") or bad params.
  explicit Lbfgs(int dimension, const LbfgsParams& params = {});

  // cost(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) -> double.
  // x (size dimension, else std::invalid_argument "x") holds the start point and is left at
  // the last accepted iterate: on kLineSearchFailed and kNonFinite that is the last point
  // whose cost and gradient were finite and accepted (the start point if none was).
  template <class Cost>
  LbfgsResult minimize(Cost&& cost, Eigen::VectorXd& x) {
    return minimize(cost, x, NoLbfgsObserver{});
  }
  // Same, calling observer(const LbfgsStep&) after each accepted step.
  template <class Cost, class Observer>
  LbfgsResult minimize(Cost&& cost, Eigen::VectorXd& x, Observer&& observer);

  int dimension() const { return dimension_; }
  const LbfgsParams& params() const { return params_; }

 private:
  enum class SearchOutcome { kAccepted, kFailed, kNonFinite };

  void check_start(const Eigen::VectorXd& x) const;
  bool gradient_converged(const Eigen::VectorXd& x) const;
  bool cost_stalled(int iteration, double cost);
  void clear_memory();
  // direction_ = -H gradient_ by the two-loop recursion (steepest descent if no pairs).
  void compute_direction();
  // Stores s = x - previous_x_, y = gradient_ - previous_gradient_ if the cautious test
  // passes; a rejected pair writes nothing (the ring's oldest pair stays intact).
  void update_memory(const Eigen::VectorXd& x);

  template <class Cost>
  SearchOutcome line_search(Cost& cost, Eigen::VectorXd& x, double& f, double& step,
                            double f0, double slope0, int& evaluations);

  static bool finite(double f, const Eigen::VectorXd& g) {
    return std::isfinite(f) && g.allFinite();
  }

  int dimension_;
  LbfgsParams params_;
  Eigen::VectorXd gradient_, previous_x_, previous_gradient_, direction_;
  Eigen::MatrixXd steps_;     // s_j columns (ring buffer)
  Eigen::MatrixXd changes_;   // y_j columns
  Eigen::VectorXd inverse_sy_, alpha_;
  std::vector<double> cost_history_;  // ring of the last past+1 costs
  int stored_ = 0;  // valid pairs
  int newest_ = -1; // ring index of the newest pair
};

template <class Cost>
Lbfgs::SearchOutcome Lbfgs::line_search(Cost& cost, Eigen::VectorXd& x, double& f,
                                        double& step, double f0, double slope0,
                                        int& evaluations) {
  // Invariant: lower satisfies Armijo but fails curvature (too short); upper fails Armijo
  // (too long). Double while no upper bound exists, bisect once one does.
  double lower = 0.0;
  double upper = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < params_.max_line_search; ++trial) {
    x.noalias() = previous_x_ + step * direction_;
    f = cost(static_cast<const Eigen::VectorXd&>(x), gradient_);
    ++evaluations;
    if (!finite(f, gradient_)) return SearchOutcome::kNonFinite;
    if (f > f0 + params_.armijo * step * slope0) {
      upper = step;
    } else if (gradient_.dot(direction_) < params_.wolfe * slope0) {
      lower = step;
    } else {
      return SearchOutcome::kAccepted;
    }
    if (std::isfinite(upper)) {
      if (upper - lower <= std::numeric_limits<double>::epsilon() * upper) break;
      step = 0.5 * (lower + upper);
    } else {
      if (lower >= params_.max_step) break;
      step = std::min(2.0 * step, params_.max_step);
    }
  }
  return SearchOutcome::kFailed;
}

template <class Cost, class Observer>
LbfgsResult Lbfgs::minimize(Cost&& cost, Eigen::VectorXd& x, Observer&& observer) {
  check_start(x);
  clear_memory();
  int evaluations = 1;
  double f = cost(static_cast<const Eigen::VectorXd&>(x), gradient_);
  if (!finite(f, gradient_)) return {LbfgsStatus::kNonFinite, 0, evaluations, f};
  if (gradient_converged(x)) return {LbfgsStatus::kConverged, 0, evaluations, f};
  cost_stalled(0, f);  // records f_0

  for (int iteration = 1;; ++iteration) {
    compute_direction();
    double slope0 = gradient_.dot(direction_);
    if (!(slope0 < 0.0)) {  // rounding in the recursion: restart from steepest descent
      clear_memory();
      compute_direction();
      slope0 = gradient_.dot(direction_);
    }
    // With no curvature information the first trial moves a unit distance.
    double step = stored_ == 0 ? 1.0 / direction_.norm() : 1.0;
    step = std::min(step, params_.max_step);

    previous_x_ = x;
    previous_gradient_ = gradient_;
    const double f0 = f;
    const SearchOutcome outcome = line_search(cost, x, f, step, f0, slope0, evaluations);
    if (outcome != SearchOutcome::kAccepted) {
      x = previous_x_;
      gradient_ = previous_gradient_;
      const LbfgsStatus status = outcome == SearchOutcome::kNonFinite
                                     ? LbfgsStatus::kNonFinite
                                     : LbfgsStatus::kLineSearchFailed;
      return {status, iteration - 1, evaluations, f0};
    }
    observer(LbfgsStep{iteration, step, f0, f, slope0, gradient_.dot(direction_), x,
                       gradient_});
    update_memory(x);

    if (gradient_converged(x)) return {LbfgsStatus::kConverged, iteration, evaluations, f};
    if (cost_stalled(iteration, f)) {
      return {LbfgsStatus::kCostStalled, iteration, evaluations, f};
    }
    if (params_.max_iterations > 0 && iteration >= params_.max_iterations) {
      return {LbfgsStatus::kMaxIterations, iteration, evaluations, f};
    }
  }
}

}  // namespace autotrans::optim
