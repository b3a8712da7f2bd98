#include "autotrans/planner/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace autotrans::planner {

PayloadTrajectory::PayloadTrajectory(std::vector<PolynomialPiece> pieces) : pieces_(std::move(pieces)) {
  start_times_.reserve(pieces_.size());
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    const PolynomialPiece& piece = pieces_[i];
    const std::string where = "piece " + std::to_string(i);
    if (!(std::isfinite(piece.duration) && piece.duration > 0.0)) {
      throw std::invalid_argument(where + ": duration must be positive and finite");
    }
    if (piece.coefficients.cols() < 6) throw std::invalid_argument(where + ": degree below 5");
    if (piece.coefficients.cols() != pieces_.front().coefficients.cols()) {
      throw std::invalid_argument(where + ": degree differs from piece 0");
    }
    if (!piece.coefficients.allFinite()) throw std::invalid_argument(where + ": non-finite coefficient");
    start_times_.push_back(total_duration_);
    total_duration_ += piece.duration;
  }
}

int PayloadTrajectory::degree() const {
  return pieces_.empty() ? -1 : static_cast<int>(pieces_.front().coefficients.cols()) - 1;
}

std::size_t PayloadTrajectory::locate(double t, double& local_time) const {
  if (pieces_.empty()) throw std::logic_error("PayloadTrajectory::locate: empty trajectory");
  t = std::clamp(t, 0.0, total_duration_);
  // Last piece starting at or before t.
  const auto after = std::upper_bound(start_times_.begin(), start_times_.end(), t);
  const std::size_t index = static_cast<std::size_t>(std::max<std::ptrdiff_t>(after - start_times_.begin() - 1, 0));
  local_time = std::min(t - start_times_[index], pieces_[index].duration);
  return index;
}

Eigen::Vector3d PayloadTrajectory::evaluate(const PolynomialPiece& piece, double tau, int order) {
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& c = piece.coefficients;
  const int n = static_cast<int>(c.cols());
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  // Horner on d^order/dtau^order sum_j c_j tau^j = sum_{j >= order} c_j j!/(j - order)! tau^(j - order).
  for (int j = n - 1; j >= order; --j) {
    double falling = 1.0;
    for (int m = 0; m < order; ++m) falling *= j - m;
    value = value * tau + falling * c.col(j);
  }
  return value;
}

Eigen::Vector3d PayloadTrajectory::derivative(double t, int order) const {
  double tau = 0.0;
  const std::size_t index = locate(t, tau);
  return evaluate(pieces_[index], tau, order);
}

Eigen::Vector3d PayloadTrajectory::derivative_extended(double t, int order) const {
  if (pieces_.empty()) throw std::logic_error("PayloadTrajectory::derivative_extended: empty trajectory");
  if (t < 0.0) return evaluate(pieces_.front(), t, order);
  if (t > total_duration_) return evaluate(pieces_.back(), t - start_times_.back(), order);
  return derivative(t, order);
}

}  // namespace autotrans::planner
