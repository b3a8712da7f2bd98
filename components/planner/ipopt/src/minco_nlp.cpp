#include "minco_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autotrans::planner {

namespace {
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using CoefficientBlock = Eigen::Matrix<double, 8, 3, Eigen::RowMajor>;  // flat index 3 j + a
// A chord's length is read as sqrt(|c_1 - c_0|^2 + eps^2), m: differentiable where two
// samples' centres coincide, and at most eps / 2 more conservative.
constexpr double kChordLengthSmoothing = 1e-4;
}  // namespace

MincoNlp::MincoNlp(const IpoptProblem& problem)
    : pieces_(static_cast<int>(problem.initial_durations.size())),
      samples_per_piece_(problem.samples_per_piece),
      time_weight_(problem.time_weight),
      min_duration_(problem.min_duration),
      safety_margin_(problem.safety_margin),
      cos_max_tilt_(std::cos(problem.limits.max_tilt)),
      limits_(problem.limits),
      bubbles_(problem.bubbles),
      distance_(*problem.esdf),
      flatness_(problem.system) {
  minco_.set_conditions(problem.head, problem.tail, pieces_);
  points_.resize(3, pieces_ - 1);
  durations_.resize(pieces_);
  sensitivity_.resize(24 * pieces_, variables());
  unit_cost_ = Eigen::MatrixX3d::Zero(8 * pieces_, 3);
  zero_durations_ = Eigen::VectorXd::Zero(pieces_);
  sample_gradients_.resize(static_cast<std::size_t>(constraints_per_sample()));
  sample_values_.resize(static_cast<std::size_t>(constraints()));
  const std::size_t centres = static_cast<std::size_t>(samples()) * bubbles_.size();
  chord_centres_.resize(centres);
  chord_distances_.resize(centres);
  chord_by_centre_.resize(centres);
  centre_by_acceleration_.resize(centres);
  chord_jacobians_.resize(3 * static_cast<Eigen::Index>(centres), variables());
}

Eigen::VectorXd MincoNlp::pack(const Eigen::Matrix3Xd& points,
                               const Eigen::VectorXd& durations) const {
  Eigen::VectorXd x(variables());
  x.head(3 * (pieces_ - 1)) = Eigen::Map<const Eigen::VectorXd>(points.data(), points.size());
  x.tail(pieces_) = durations;
  return x;
}

void MincoNlp::unpack(const double* x, Eigen::Matrix3Xd& points,
                      Eigen::VectorXd& durations) const {
  points = Eigen::Map<const Eigen::Matrix3Xd>(x, 3, pieces_ - 1);
  durations = Eigen::Map<const Eigen::VectorXd>(x + 3 * (pieces_ - 1), pieces_);
}

bool MincoNlp::load(const double* x) {
  const Eigen::Map<const Eigen::VectorXd> given(x, variables());
  if (loaded_x_.size() == given.size() && loaded_x_ == given) return true;
  loaded_x_.resize(0);
  sensitivity_valid_ = false;
  if (!given.allFinite()) return false;
  unpack(x, points_, durations_);
  if (!(durations_.minCoeff() > 0.0)) return false;
  minco_.set_parameters(points_, durations_);
  loaded_x_ = given;
  return true;
}

void MincoNlp::update_sensitivity() {
  if (sensitivity_valid_) return;
  const int interior = 3 * (pieces_ - 1);
  for (int row = 0; row < 8 * pieces_; ++row) {
    for (int axis = 0; axis < 3; ++axis) {
      unit_cost_(row, axis) = 1.0;
      minco_.propagate_gradient(unit_cost_, zero_durations_, point_gradient_, duration_gradient_);
      unit_cost_(row, axis) = 0.0;
      auto out = sensitivity_.row(3 * row + axis);
      out.head(interior) = Eigen::Map<const Eigen::RowVectorXd>(point_gradient_.data(), interior);
      out.tail(pieces_) = duration_gradient_.transpose();
    }
  }
  sensitivity_valid_ = true;
}

Eigen::Matrix<double, 3, 6> MincoNlp::sample_derivatives(int piece, double t) const {
  const auto block = minco_.coefficients().middleRows<8>(8 * piece);
  Eigen::Matrix<double, 3, 6> derivatives;
  for (int order = 0; order < 6; ++order) {
    derivatives.col(order) = block.transpose() * Minco::basis(order, t);
  }
  return derivatives;
}

void MincoNlp::evaluate_sample(int sample, const Eigen::Matrix<double, 3, 6>& derivatives, double* values,
                               SampleGradient* gradients) {
  PayloadDerivatives d;
  d.position = derivatives.col(0);
  d.velocity = derivatives.col(1);
  d.acceleration = derivatives.col(2);
  d.jerk = derivatives.col(3);
  d.snap = derivatives.col(4);
  const double gravity = flatness_.params().gravity;

  const Eigen::Vector3d thrust = flatness_.thrust_vector(d.acceleration, d.jerk, d.snap);
  const double thrust_norm = thrust.norm();
  const Eigen::Vector3d thrust_dir = thrust / thrust_norm;
  values[0] = thrust_norm - limits_.thrust_max;
  values[1] = limits_.thrust_min - thrust_norm;
  values[2] = cos_max_tilt_ - thrust_dir.z();
  values[3] = d.velocity.squaredNorm() - limits_.max_speed * limits_.max_speed;
  values[4] = d.acceleration.squaredNorm() - limits_.max_acceleration * limits_.max_acceleration;
  values[5] = (-gravity + limits_.taut_margin) - d.acceleration.z();
  if (gradients) {
    for (int c = 0; c < constraints_per_sample(); ++c) gradients[c].setZero();
  }
  // Bubble: d centre / d x_L = I, d centre / d a_L = cable_point_jacobian.
  for (std::size_t b = 0; b < bubbles_.size(); ++b) {
    const double fraction = bubbles_[b].cable_fraction;
    const std::size_t k = static_cast<std::size_t>(sample) * bubbles_.size() + b;  // kept for the chords
    const Eigen::Vector3d& centre = chord_centres_[k] = flatness_.cable_point(d.position, d.acceleration, fraction);
    const Eigen::Vector3d& by_centre = chord_by_centre_[k];
    const double distance = chord_distances_[k] = distance_.distance(centre, chord_by_centre_[k]);
    values[kLimitConstraints + b] = bubbles_[b].radius + safety_margin_ - distance;
    if (!gradients) continue;
    SampleGradient& g = gradients[kLimitConstraints + b];
    g.col(0) = -by_centre;
    const Eigen::Matrix3d& by_acceleration = centre_by_acceleration_[k] =
        flatness_.cable_point_jacobian(d.acceleration, fraction);
    g.col(2) = -by_acceleration.transpose() * by_centre;
  }
  if (!gradients) return;

  // Thrust terms: dc/dF pulled back to (a, j, s) by the flatness map's reverse mode.
  //   d|F|/dF = F/|F|;  d(F.z/|F|)/dF = (e_z - cos(tilt) F/|F|) / |F|.
  const Eigen::Vector3d by_thrust[3] = {
      thrust_dir, -thrust_dir,
      -(Eigen::Vector3d::UnitZ() - thrust_dir.z() * thrust_dir) / thrust_norm};
  for (int c = 0; c < 3; ++c) {
    FlatStateGradient upstream;
    upstream.thrust_vector = by_thrust[c];
    PayloadGradient pulled;
    flatness_.backward(d, upstream, pulled);
    gradients[c].col(2) = pulled.acceleration;
    gradients[c].col(3) = pulled.jerk;
    gradients[c].col(4) = pulled.snap;
  }
  gradients[3].col(1) = 2.0 * d.velocity;
  gradients[4].col(2) = 2.0 * d.acceleration;
  gradients[5].col(2) = -Eigen::Vector3d::UnitZ();
}

void MincoNlp::record_centre_jacobian(int sample, int piece, double tau, const Eigen::Matrix<double, 8, 5>& basis,
                                      const Eigen::Matrix<double, 3, 6>& z) {
  const auto piece_sensitivity = sensitivity_.middleRows(24 * piece, 24);
  for (std::size_t b = 0; b < bubbles_.size(); ++b) {
    // centre = x_L - s l rho(a_L): d centre / d z_0 = I, d centre / d z_2 = E (cable point
    // Jacobian), so d centre_r / d C_{j, a} = beta_0,j delta_ra + beta_2,j E_ra, and through
    // t = tau T_i, d centre / d T_i = tau (z_1 + E z_3).
    const Eigen::Index k = static_cast<Eigen::Index>(sample) * static_cast<Eigen::Index>(bubbles_.size()) +
                           static_cast<Eigen::Index>(b);
    const Eigen::Matrix3d& by_acceleration = centre_by_acceleration_[static_cast<std::size_t>(k)];
    Eigen::Matrix<double, 3, 24> by_coefficients;
    for (int row = 0; row < 8; ++row) {
      by_coefficients.middleCols<3>(3 * row) =
          basis(row, 0) * Eigen::Matrix3d::Identity() + basis(row, 2) * by_acceleration;
    }
    auto jacobian = chord_jacobians_.middleRows(3 * k, 3);
    jacobian.noalias() = by_coefficients * piece_sensitivity;
    jacobian.col(3 * (pieces_ - 1) + piece) += tau * (z.col(1) + by_acceleration * z.col(3));
  }
}

void MincoNlp::chord_values(double* values) const {
  const std::size_t bubble_count = bubbles_.size();
  for (int k = 0; k + 1 < samples(); ++k) {
    for (std::size_t b = 0; b < bubble_count; ++b) {
      const std::size_t here = static_cast<std::size_t>(k) * bubble_count + b, next = here + bubble_count;
      const double length = std::sqrt((chord_centres_[next] - chord_centres_[here]).squaredNorm() +
                                      kChordLengthSmoothing * kChordLengthSmoothing);
      values[here] = bubbles_[b].radius - 0.5 * (chord_distances_[here] + chord_distances_[next] - length);
    }
  }
}

bool MincoNlp::objective(const double* x, double& value) {
  if (!load(x)) return false;
  value = minco_.energy() + time_weight_ * durations_.sum();
  return std::isfinite(value);
}

bool MincoNlp::objective_gradient(const double* x, double* gradient) {
  if (!load(x)) return false;
  minco_.energy_gradient_coefficients(coefficient_gradient_);
  minco_.energy_gradient_durations(duration_gradient_);
  minco_.propagate_gradient(coefficient_gradient_, duration_gradient_, point_gradient_,
                            duration_gradient_);
  Eigen::Map<Eigen::VectorXd> out(gradient, variables());
  out.head(3 * (pieces_ - 1)) =
      Eigen::Map<const Eigen::VectorXd>(point_gradient_.data(), 3 * (pieces_ - 1));
  out.tail(pieces_) = duration_gradient_.array() + time_weight_;
  return out.allFinite();
}

bool MincoNlp::constraint_values(const double* x, double* values) {
  if (!load(x)) return false;
  const int per_sample = constraints_per_sample();
  for (int piece = 0; piece < pieces_; ++piece) {
    for (int j = 0; j < samples_per_piece_; ++j) {
      const double t = sample_tau(j) * durations_(piece);
      const int sample = piece * samples_per_piece_ + j;
      evaluate_sample(sample, sample_derivatives(piece, t), values + sample * per_sample, nullptr);
    }
  }
  chord_values(values + sample_constraints());
  return Eigen::Map<const Eigen::VectorXd>(values, constraints()).allFinite();
}

bool MincoNlp::constraint_jacobian(const double* x, double* jacobian) {
  if (!load(x)) return false;
  update_sensitivity();
  const int n = variables();
  const int per_sample = constraints_per_sample();
  Eigen::Map<RowMajorMatrix> out(jacobian, constraints(), n);
  for (int piece = 0; piece < pieces_; ++piece) {
    const auto piece_sensitivity = sensitivity_.middleRows(24 * piece, 24);
    for (int j = 0; j < samples_per_piece_; ++j) {
      const double tau = sample_tau(j);
      const double t = tau * durations_(piece);
      Eigen::Matrix<double, 8, 5> basis;  // beta_0..beta_4 at t
      for (int order = 0; order < 5; ++order) basis.col(order) = Minco::basis(order, t);
      const Eigen::Matrix<double, 3, 6> derivatives = sample_derivatives(piece, t);
      double* values = sample_values_.data();
      const int sample = piece * samples_per_piece_ + j;
      evaluate_sample(sample, derivatives, values, sample_gradients_.data());
      record_centre_jacobian(sample, piece, tau, basis, derivatives);
      const int first_row = sample * per_sample;
      for (int c = 0; c < per_sample; ++c) {
        const SampleGradient& g = sample_gradients_[static_cast<std::size_t>(c)];
        // dc/dC_i = sum_k beta_k g_k^T, flattened as 3 j + a like the sensitivity rows.
        const CoefficientBlock by_coefficients = basis * g.transpose();
        auto row = out.row(first_row + c);
        row.noalias() =
            Eigen::Map<const Eigen::RowVectorXd>(by_coefficients.data(), 24) * piece_sensitivity;
        // Explicit dependence through t = tau T_i: d z_k / dT_i = tau z_{k+1}.
        row(3 * (pieces_ - 1) + piece) += tau * g.cwiseProduct(derivatives.rightCols<5>()).sum();
      }
    }
  }
  // Chord rows: d/dx of r - (d_0 + d_1 - |c_1 - c_0|) / 2 with d d_k / dx = grad d_k^T J_k
  // and d |c_1 - c_0| / dx = u^T (J_1 - J_0), u the unit chord.
  const std::size_t bubble_count = bubbles_.size();
  for (int k = 0; k + 1 < samples(); ++k) {
    for (std::size_t b = 0; b < bubble_count; ++b) {
      const std::size_t here = static_cast<std::size_t>(k) * bubble_count + b, next = here + bubble_count;
      const Eigen::Vector3d chord = chord_centres_[next] - chord_centres_[here];
      const Eigen::Vector3d unit =
          chord / std::sqrt(chord.squaredNorm() + kChordLengthSmoothing * kChordLengthSmoothing);
      const auto jacobian_here = chord_jacobians_.middleRows(3 * static_cast<Eigen::Index>(here), 3);
      const auto jacobian_next = chord_jacobians_.middleRows(3 * static_cast<Eigen::Index>(next), 3);
      out.row(sample_constraints() + static_cast<int>(here)).noalias() =
          0.5 * ((-unit - chord_by_centre_[here]).transpose() * jacobian_here +
                 (unit - chord_by_centre_[next]).transpose() * jacobian_next);
    }
  }
  return out.allFinite();
}

double MincoNlp::energy(const double* x) {
  if (!load(x)) return std::numeric_limits<double>::quiet_NaN();
  return minco_.energy();
}

double MincoNlp::max_violation(const double* x) {
  std::vector<double>& values = sample_values_;
  if (!constraint_values(x, values.data())) return std::numeric_limits<double>::infinity();
  double worst = std::max(0.0, *std::max_element(values.begin(), values.end()));
  worst = std::max(worst, min_duration_ - durations_.minCoeff());
  return worst;
}

}  // namespace autotrans::planner
