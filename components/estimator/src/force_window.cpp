#include "autotrans/estimator/force_window.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::estimator {

namespace {

void require(bool condition, const char* field, const std::string& rule, double value) {
  if (!condition) throw std::invalid_argument(std::string(field) + " " + rule + " (got " + std::to_string(value) + ")");
}

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

}  // namespace

void ForceWindowParams::validate() const {
  require(quad_mass > 0 && std::isfinite(quad_mass), "quad_mass", "must be positive", quad_mass);
  require(payload_mass > 0 && std::isfinite(payload_mass), "payload_mass", "must be positive", payload_mass);
  require(gravity > 0 && std::isfinite(gravity), "gravity", "must be positive", gravity);
  require(size >= 1 && size <= 1000, "size", "must be in [1, 1000]", size);
  require(huber_threshold > 0, "huber_threshold", "must be positive", huber_threshold);
  require(regularization >= 0 && std::isfinite(regularization), "regularization", "must not be negative", regularization);
  require(regularization_threshold > 0, "regularization_threshold", "must be positive", regularization_threshold);
}

double huber(const Eigen::Vector3d& residual, double threshold, Eigen::Vector3d& gradient) {
  const double norm = residual.norm();
  if (norm <= threshold) {
    gradient = residual;
    return 0.5 * norm * norm;
  }
  gradient = residual * (threshold / norm);
  return threshold * (norm - 0.5 * threshold);
}

ForceWindow::ForceWindow(const ForceWindowParams& params) : params_(params) {
  params.validate();
  slots_.resize(static_cast<size_t>(params.size));
}

void ForceWindow::clear() {
  count_ = 0;
  newest_ = -1;
}

int ForceWindow::push(const WindowSample& sample) {
  newest_ = (newest_ + 1) % params_.size;
  if (count_ < params_.size) ++count_;
  Slot& slot = slots_[static_cast<size_t>(newest_)];
  const double g = params_.gravity;
  slot.cable_direction = sample.cable_direction.normalized();
  // u = m_Q (a_Q + g e_z) - t;  s = u + m_L (a_L + g e_z)
  slot.quad_force = params_.quad_mass * (sample.quad_acceleration + g * kUp) - sample.thrust;
  slot.total_force = slot.quad_force + params_.payload_mass * (sample.payload_acceleration + g * kUp);
  return newest_;
}

Eigen::Matrix<double, 6, 1> ForceWindow::exact_forces(int slot_index) const {
  const Slot& slot = slots_[static_cast<size_t>(slot_index)];
  const Eigen::Vector3d& rho = slot.cable_direction;
  const Eigen::Vector3d across = slot.quad_force - rho * rho.dot(slot.quad_force);  // P u
  Eigen::Matrix<double, 6, 1> forces;
  forces << across + rho * rho.dot(slot.total_force),                             // f_Q = P u + rho rho^T s
      slot.total_force - rho * rho.dot(slot.total_force) - across;                 // f_L = P (s - u)
  return forces;
}

Eigen::Matrix<double, 6, 1> ForceWindow::mean(const Eigen::VectorXd& x) const {
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = 0; k < count_; ++k) sum += x.segment<6>(6 * k);
  return count_ > 0 ? Eigen::Matrix<double, 6, 1>(sum / count_) : sum;
}

double ForceWindow::cost(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  gradient.setZero();
  // Valid slots are 0 .. count_-1: the ring fills from slot 0 and stays full after.
  const double d = params_.huber_threshold, d_reg = params_.regularization_threshold, k_r = params_.regularization;
  double total = 0;
  Eigen::Vector3d psi;
  for (int k = 0; k < count_; ++k) {
    const Slot& slot = slots_[static_cast<size_t>(k)];
    const Eigen::Vector3d& rho = slot.cable_direction;
    const Eigen::Vector3d quad = x.segment<3>(6 * k), payload = x.segment<3>(6 * k + 3);
    auto quad_gradient = gradient.segment<3>(6 * k);
    auto payload_gradient = gradient.segment<3>(6 * k + 3);
    // r1 = f_Q + f_L - s: d/df_Q = d/df_L = psi(r1)
    total += huber(quad + payload - slot.total_force, d, psi);
    quad_gradient += psi;
    payload_gradient += psi;
    // r2 = P (f_Q - u): d/df_Q = P psi(r2) = psi(r2) (already orthogonal to rho)
    const Eigen::Vector3d quad_error = quad - slot.quad_force;
    total += huber(quad_error - rho * rho.dot(quad_error), d, psi);
    quad_gradient += psi;
    // r3 = rho . f_L: d/df_L = rho psi(r3)
    total += huber(Eigen::Vector3d(rho.dot(payload), 0, 0), d, psi);
    payload_gradient += rho * psi.x();
  }
  if (k_r == 0 || count_ == 0) return total;
  const Eigen::Matrix<double, 6, 1> average = mean(x);
  Eigen::Matrix<double, 6, 1> psi_sum = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = 0; k < count_; ++k) {
    for (int part = 0; part < 2; ++part) {  // f_Q, f_L
      const int at = 6 * k + 3 * part;
      total += k_r * huber(x.segment<3>(at) - average.segment<3>(3 * part), d_reg, psi);
      gradient.segment<3>(at) += k_r * psi;
      psi_sum.segment<3>(3 * part) += psi;
    }
  }
  // through the means: -(k_r / n) sum_i psi_i on every slot
  for (int k = 0; k < count_; ++k) gradient.segment<6>(6 * k) -= (k_r / count_) * psi_sum;
  return total;
}

}  // namespace autotrans::estimator
