#include "autotrans/optim/lbfgs.hpp"

#include <stdexcept>
#include <string>

namespace autotrans::optim {
namespace {

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("LbfgsParams.") + field + " " + rule);
}

}  // namespace

void LbfgsParams::validate() const {
  require(memory > 0, "memory", "must be > 0");
  require(std::isfinite(gradient_tolerance) && gradient_tolerance >= 0.0,
          "gradient_tolerance", "must be finite and >= 0");
  require(std::isfinite(relative_cost_tolerance) && relative_cost_tolerance >= 0.0,
          "relative_cost_tolerance", "must be finite and >= 0");
  require(past > 0 || relative_cost_tolerance == 0.0, "past",
          "must be > 0 when relative_cost_tolerance > 0");
  require(past >= 0, "past", "must be >= 0");
  require(max_iterations >= 0, "max_iterations", "must be >= 0");
  require(max_line_search > 0, "max_line_search", "must be > 0");
  require(armijo > 0.0 && armijo < 1.0, "armijo", "must lie in (0, 1)");
  require(wolfe > armijo && wolfe < 1.0, "wolfe", "must lie in (armijo, 1)");
  require(max_step > 0.0 && !std::isnan(max_step), "max_step", "must be > 0");
  require(std::isfinite(cautious_epsilon) && cautious_epsilon >= 0.0, "cautious_epsilon",
          "must be finite and >= 0");
}

const char* to_string(LbfgsStatus status) {
  switch (status) {
    case LbfgsStatus::kConverged: return "converged";
    case LbfgsStatus::kCostStalled: return "cost stalled";
    case LbfgsStatus::kMaxIterations: return "maximum iterations reached";
    case LbfgsStatus::kLineSearchFailed: return "line search failed";
    case LbfgsStatus::kNonFinite: return "non-finite cost or gradient";
  }
  return "unknown";
}

Lbfgs::Lbfgs(int dimension, const LbfgsParams& params)
    : dimension_(dimension), params_(params) {
  if (dimension <= 0) throw std::invalid_argument("Lbfgs dimension must be > 0");
  params_.validate();
  gradient_.resize(dimension);
  previous_x_.resize(dimension);
  previous_gradient_.resize(dimension);
  direction_.resize(dimension);
  steps_.resize(dimension, params_.memory);
  changes_.resize(dimension, params_.memory);
  inverse_sy_.resize(params_.memory);
  alpha_.resize(params_.memory);
  cost_history_.assign(static_cast<std::size_t>(params_.past) + 1, 0.0);
}

void Lbfgs::check_start(const Eigen::VectorXd& x) const {
  if (x.size() != dimension_) {
    throw std::invalid_argument("Lbfgs::minimize x has size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(dimension_));
  }
}

bool Lbfgs::gradient_converged(const Eigen::VectorXd& x) const {
  const double scale = std::max(1.0, x.lpNorm<Eigen::Infinity>());
  return gradient_.lpNorm<Eigen::Infinity>() <= params_.gradient_tolerance * scale;
}

bool Lbfgs::cost_stalled(int iteration, double cost) {
  const int slots = static_cast<int>(cost_history_.size());
  cost_history_[static_cast<std::size_t>(iteration % slots)] = cost;
  if (params_.relative_cost_tolerance <= 0.0 || iteration < params_.past) return false;
  const double past_cost =
      cost_history_[static_cast<std::size_t>((iteration - params_.past) % slots)];
  return (past_cost - cost) / std::max(1.0, std::abs(cost)) < params_.relative_cost_tolerance;
}

void Lbfgs::clear_memory() {
  stored_ = 0;
  newest_ = -1;
}

void Lbfgs::compute_direction() {
  // Two-loop recursion (Nocedal & Wright, Algorithm 7.4): direction = -H_k g_k with
  // H_k^0 = (s.y / y.y) I from the newest pair.
  direction_ = -gradient_;
  if (stored_ == 0) return;
  const int m = params_.memory;
  for (int k = 0; k < stored_; ++k) {  // newest to oldest
    const int j = (newest_ - k + m) % m;
    alpha_(j) = inverse_sy_(j) * steps_.col(j).dot(direction_);
    direction_.noalias() -= alpha_(j) * changes_.col(j);
  }
  direction_ *= 1.0 / (inverse_sy_(newest_) * changes_.col(newest_).squaredNorm());
  for (int k = stored_ - 1; k >= 0; --k) {  // oldest to newest
    const int j = (newest_ - k + m) % m;
    const double beta = inverse_sy_(j) * changes_.col(j).dot(direction_);
    direction_.noalias() += (alpha_(j) - beta) * steps_.col(j);
  }
}

void Lbfgs::update_memory(const Eigen::VectorXd& x) {
  // Test the pair before storing it: when the memory is full, the slot after the newest
  // pair holds the oldest pair still in use, which a rejected pair must not overwrite.
  // (Lazy expressions: no temporaries, no allocation.)
  const auto s = x - previous_x_;
  const auto y = gradient_ - previous_gradient_;
  const double sy = s.dot(y);
  const double scale = s.norm() * y.norm();
  if (!(sy > params_.cautious_epsilon * scale) || !(sy > 0.0)) return;  // skip the pair
  const int m = params_.memory;
  const int slot = (newest_ + 1) % m;
  steps_.col(slot).noalias() = s;
  changes_.col(slot).noalias() = y;
  inverse_sy_(slot) = 1.0 / sy;
  newest_ = slot;
  stored_ = std::min(stored_ + 1, m);
}

}  // namespace autotrans::optim
