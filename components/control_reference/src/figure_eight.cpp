#include "autotrans/control_reference/figure_eight.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::control_reference {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kOrders = 6;  // position .. crackle

// sigma(s) = 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7 and its integral
// Sigma(s) = 7 s^5 - 14 s^6 + 10 s^7 - 5/2 s^8 (Sigma(1) = 1/2), as ascending
// coefficients; derivative k of a polynomial evaluated directly.
constexpr double kSmoothStepIntegral[9] = {0, 0, 0, 0, 0, 7, -14, 10, -2.5};

double polynomial_derivative(const double* coefficients, int size, double s, int order) {
  double value = 0, power = 1;
  for (int j = order; j < size; ++j) {
    double factor = 1;
    for (int m = 0; m < order; ++m) factor *= static_cast<double>(j - m);
    value += coefficients[j] * factor * power;
    power *= s;
  }
  return value;
}

// Taylor coefficients (c_n = f^(n) / n!) of sin(k theta) and cos(k theta) from those
// of theta, by the recurrences n s_n = sum_{j=1}^n j u_j c_{n-j}, n c_n = -sum j u_j s_{n-j}
// with u = k theta.
void sin_cos_series(const double theta[kOrders], double k, double sin_out[kOrders], double cos_out[kOrders]) {
  double u[kOrders];
  for (int n = 0; n < kOrders; ++n) u[n] = k * theta[n];
  sin_out[0] = std::sin(u[0]);
  cos_out[0] = std::cos(u[0]);
  for (int n = 1; n < kOrders; ++n) {
    double s = 0, c = 0;
    for (int j = 1; j <= n; ++j) {
      s += j * u[j] * cos_out[n - j];
      c -= j * u[j] * sin_out[n - j];
    }
    sin_out[n] = s / n;
    cos_out[n] = c / n;
  }
}

}  // namespace

void FigureEightParams::validate() const {
  auto positive = [](double value, const char* name) {
    if (!(value > 0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("FigureEightParams.") + name + " must be positive and finite");
  };
  positive(max_speed, "max_speed");
  positive(max_acceleration, "max_acceleration");
  positive(laps, "laps");
  positive(ramp_periods, "ramp_periods");
  positive(piece_duration, "piece_duration");
  const double half_turns = 2 * (laps + ramp_periods);
  if (std::abs(half_turns - std::round(half_turns)) > 1e-9)
    throw std::invalid_argument("FigureEightParams.laps + ramp_periods must be a multiple of 1/2 (the path must end at the centre)");
  if (!centre.allFinite()) throw std::invalid_argument("FigureEightParams.centre must be finite");
}

FigureEight::FigureEight(const FigureEightParams& params) : params_(params) {
  params_.validate();
  frequency_ = 8.0 * std::sqrt(2.0) * params_.max_acceleration / (17.0 * params_.max_speed);
  amplitude_ = params_.max_speed / (std::sqrt(2.0) * frequency_);
  const double period = 2 * kPi / frequency_;
  ramp_time_ = params_.ramp_periods * period;
  duration_ = 2 * ramp_time_ + params_.laps * period;
}

void FigureEight::phase(double t, double out[6]) const {
  t = std::clamp(t, 0.0, duration_);
  const double w = frequency_, tr = ramp_time_;
  // theta = w T_r Sigma(t / T_r) on the ramp-in (Sigma(1) = 1/2, so w T_r / 2 at its end).
  const double ramp_phase = 0.5 * w * tr;
  const double middle = duration_ - 2 * tr;
  auto ramp = [&](double s, double sign) {
    // d^k/dt^k of w T_r Sigma(s), s = (t - t0) sign / T_r: w T_r (sign / T_r)^k Sigma^(k)(s)
    for (int k = 0; k < kOrders; ++k)
      out[k] = w * tr * std::pow(sign / tr, k) * polynomial_derivative(kSmoothStepIntegral, 9, s, k);
  };
  if (t <= tr) {
    ramp(t / tr, 1.0);
  } else if (t < tr + middle) {
    out[0] = ramp_phase + w * (t - tr);
    out[1] = w;
    for (int k = 2; k < kOrders; ++k) out[k] = 0;
  } else {
    // mirrored: theta(t) = theta(T) - w T_r Sigma((T - t) / T_r), theta(T) = w (middle + T_r)
    ramp((duration_ - t) / tr, -1.0);
    out[0] = 2 * ramp_phase + w * middle - out[0];
    for (int k = 1; k < kOrders; ++k) out[k] = -out[k];
  }
}

Eigen::Vector3d FigureEight::derivative(double t, int order) const {
  if (order < 0 || order >= kOrders) throw std::invalid_argument("FigureEight::derivative: order must be 0..5");
  double theta[kOrders];
  phase(t, theta);
  double factorial = 1;
  for (int n = 1; n < kOrders; ++n) {
    factorial *= n;
    theta[n] /= factorial;  // Taylor coefficients
  }
  double s1[kOrders], c1[kOrders], s2[kOrders], c2[kOrders];
  sin_cos_series(theta, 1.0, s1, c1);
  sin_cos_series(theta, 2.0, s2, c2);
  double order_factorial = 1;
  for (int n = 2; n <= order; ++n) order_factorial *= n;
  Eigen::Vector3d result(amplitude_ * s1[order] * order_factorial, 0.5 * amplitude_ * s2[order] * order_factorial, 0);
  if (order == 0) result += params_.centre;
  return result;
}

planner::PayloadTrajectory FigureEight::trajectory() const {
  const int count = std::max(1, static_cast<int>(std::ceil(duration_ / params_.piece_duration - 1e-9)));
  const double h = duration_ / count;
  // p(tau) = sum_j c_j tau^j: c_0..c_3 from the start derivatives (c_j = p^(j)(0) / j!),
  // c_4..c_7 from p^(m)(h) = end derivative m, m = 0..3: rows sum_{j=4}^7 j!/(j-m)! h^(j-m) c_j.
  Eigen::Matrix4d end_rows;
  for (int m = 0; m < 4; ++m)
    for (int j = 4; j < 8; ++j) {
      double factor = 1;
      for (int r = 0; r < m; ++r) factor *= static_cast<double>(j - r);
      end_rows(m, j - 4) = factor * std::pow(h, j - m);
    }
  const Eigen::FullPivLU<Eigen::Matrix4d> solver(end_rows);
  std::vector<planner::PolynomialPiece> pieces(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double t0 = i * h, t1 = (i + 1) * h;
    planner::PolynomialPiece& piece = pieces[static_cast<size_t>(i)];
    piece.duration = h;
    piece.coefficients.setZero(3, 8);
    double factorial = 1;
    for (int j = 0; j < 4; ++j) {
      if (j > 1) factorial *= j;
      piece.coefficients.col(j) = derivative(t0, j) / factorial;
    }
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector4d rhs;
      for (int m = 0; m < 4; ++m) {
        double known = 0;
        for (int j = m; j < 4; ++j) {
          double factor = 1;
          for (int r = 0; r < m; ++r) factor *= static_cast<double>(j - r);
          known += factor * piece.coefficients(axis, j) * std::pow(h, j - m);
        }
        rhs(m) = derivative(t1, m)(axis) - known;
      }
      piece.coefficients.block<1, 4>(axis, 4) = solver.solve(rhs).transpose();
    }
  }
  return planner::PayloadTrajectory(std::move(pieces));
}

}  // namespace autotrans::control_reference
