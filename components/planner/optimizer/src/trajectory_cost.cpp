#include "autotrans/planner/trajectory_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "autotrans/optim/parallel_for.hpp"
#include "autotrans/planner/virtual_time.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {
namespace {

constexpr int kN = Minco::kCoefficientsPerPiece;
// Derivative orders the penalties read: position .. snap; the time gradient also needs
// the next order (crackle), so samples hold kOrders + 1 derivatives.
constexpr int kOrders = 5;

void require(bool ok, const std::string& field, const std::string& rule) {
  if (!ok) throw std::invalid_argument("TrajectoryCostParams." + field + " must be " + rule);
}

}  // namespace

void TrajectoryCostParams::validate() const {
  require(std::isfinite(energy_weight) && energy_weight >= 0.0, "energy_weight", "finite and >= 0");
  require(std::isfinite(time_weight) && time_weight >= 0.0, "time_weight", "finite and >= 0");
  require(samples_per_piece >= 1, "samples_per_piece", ">= 1");
  require(std::isfinite(collision.weight) && collision.weight >= 0.0, "collision.weight",
          "finite and >= 0");
  require(std::isfinite(collision.smoothing) && collision.smoothing > 0.0, "collision.smoothing",
          "finite and > 0");
  require(std::isfinite(safety_margin) && safety_margin >= 0.0, "safety_margin", "finite and >= 0");
  require(std::isfinite(payload_radius) && payload_radius > 0.0, "payload_radius", "finite and > 0");
  require(std::isfinite(quadrotor_radius) && quadrotor_radius > 0.0, "quadrotor_radius",
          "finite and > 0");
  require(std::isfinite(cable_bubble_radius) && cable_bubble_radius > 0.0, "cable_bubble_radius",
          "finite and > 0");
  require(threads >= 1 && threads <= 64, "threads", "in [1, 64]");
  system.validate();
  limits.validate();
  feasibility.validate();
}

TrajectoryCost::TrajectoryCost(const TrajectoryCostParams& params, const ClearanceField& field)
    : params_((params.validate(), params)),
      field_(field),
      feasibility_(params.system, params.limits, params.feasibility) {
  const WholeBodyBubbles layout(params.system.cable_length, params.payload_radius,
                                params.quadrotor_radius, params.cable_bubble_radius);
  const double lipschitz = field.lipschitz_bound();
  skipping_ = std::isfinite(lipschitz);
  const double half_length = 0.5 * params.system.cable_length;
  for (const WholeBodyBubbles::Bubble& bubble : layout.bubbles()) {
    const double required = bubble.radius + params.safety_margin;
    const double skip_above =
        skipping_ ? required + lipschitz * std::abs(bubble.distance_from_payload - half_length)
                  : std::numeric_limits<double>::infinity();
    bubbles_.push_back({bubble, required, skip_above});
  }
  if (params.threads > 1) workers_ = std::make_unique<optim::ParallelFor>(params.threads);
}

TrajectoryCost::~TrajectoryCost() = default;

void TrajectoryCost::set_boundary(const BoundaryState& head, const BoundaryState& tail,
                                  int pieces) {
  minco_.set_conditions(head, tail, pieces);
  points_.setZero(3, pieces - 1);
  durations_.setOnes(pieces);
  cost_by_coefficients_.setZero(kN * pieces, 3);
  cost_by_durations_.setZero(pieces);
  collision_by_piece_.setZero(pieces);
  feasibility_by_piece_.setZero(pieces);
  total_by_points_.setZero(3, pieces - 1);
  total_by_durations_.setZero(pieces);
}

void TrajectoryCost::pack(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations,
                          Eigen::VectorXd& x) const {
  const int m = pieces();
  if (points.cols() != m - 1 || durations.size() != m) {
    throw std::invalid_argument("TrajectoryCost::pack: expected 3 x " + std::to_string(m - 1) +
                                " points and " + std::to_string(m) + " durations");
  }
  x.resize(dimension());
  x.head(3 * (m - 1)) = points.reshaped();
  for (int i = 0; i < m; ++i) x(3 * (m - 1) + i) = virtual_from_duration(durations(i));
}

double TrajectoryCost::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
  const int m = pieces();
  const int point_values = 3 * (m - 1);
  if (x.size() != dimension()) throw std::invalid_argument("TrajectoryCost: x has the wrong size");
  points_.reshaped() = x.head(point_values);
  for (int i = 0; i < m; ++i) durations_(i) = duration_from_virtual(x(point_values + i));
  minco_.set_parameters(points_, durations_);

  // Energy and time terms: partials at fixed coefficients (minco.hpp).
  breakdown_ = CostBreakdown{};
  breakdown_.energy = params_.energy_weight * minco_.energy();
  breakdown_.time = params_.time_weight * durations_.sum();
  minco_.energy_gradient_coefficients(cost_by_coefficients_);
  minco_.energy_gradient_durations(cost_by_durations_);
  cost_by_coefficients_ *= params_.energy_weight;
  cost_by_durations_ *= params_.energy_weight;
  cost_by_durations_.array() += params_.time_weight;

  accumulate_penalties();

  minco_.propagate_gradient(cost_by_coefficients_, cost_by_durations_, total_by_points_,
                            total_by_durations_);
  gradient.resize(dimension());
  gradient.head(point_values) = total_by_points_.reshaped();
  for (int i = 0; i < m; ++i) {
    gradient(point_values + i) =
        total_by_durations_(i) * duration_derivative(x(point_values + i));
  }
  return breakdown_.total();
}

// Quadrature of the per-sample penalty g (header comment). With h_i = T_i / K, sample j at
// t_j = j h_i and trapezoid weight w_j, piece i contributes P_i = h_i sum_j w_j g(z(t_j)),
// z_r(t) = C_i^T beta_r(t). At fixed T: dP_i/dC_i = h_i sum_j w_j sum_r beta_r(t_j) g_r^T with
// g_r = dg/dz_r. Varying T_i moves both h_i (dh_i/dT_i = 1/K) and every t_j (dt_j/dT_i = j/K),
// and dz_r(t)/dt = z_{r+1}(t), so
//   dP_i/dT_i = sum_j w_j [ g / K + h_i (j / K) sum_r g_r . z_{r+1}(t_j) ].
void TrajectoryCost::accumulate_penalties() {
  auto piece = [this](int i) { accumulate_piece(i); };
  if (workers_) {
    workers_->run(pieces(), piece);
  } else {
    for (int i = 0; i < pieces(); ++i) piece(i);
  }
  for (int i = 0; i < pieces(); ++i) {
    breakdown_.collision += collision_by_piece_(i);
    breakdown_.feasibility += feasibility_by_piece_(i);
  }
}

void TrajectoryCost::accumulate_piece(int i) {
  const int samples = params_.samples_per_piece;
  Eigen::Vector3d z[kOrders + 1];
  Eigen::Vector3d grad[kOrders];
  PolynomialBasis basis[kOrders + 1];
  // Fixed-size copies: the products below then run on 8 x 3 blocks at compile-time size.
  const Eigen::Matrix<double, kN, 3> coefficients = minco_.coefficients().middleRows<kN>(kN * i);
  Eigen::Matrix<double, kN, 3> cost_by_piece = Eigen::Matrix<double, kN, 3>::Zero();
  const double step = durations_(i) / samples;
  double collision_total = 0.0, feasibility_total = 0.0;
  double& by_duration = cost_by_durations_(i);
  for (int j = 0; j <= samples; ++j) {
    const double trapezoid = (j == 0 || j == samples) ? 0.5 : 1.0;
    const double fraction = double(j) / samples;
    const double t = fraction * durations_(i);
    Minco::bases(t, kOrders + 1, basis);
    for (int r = 0; r < kOrders; ++r) z[r].noalias() = coefficients.transpose() * basis[r];
    for (int r = 0; r < kOrders; ++r) grad[r].setZero();
    double collision = 0.0;
    const double g = sample_penalty(z, grad, collision);
    const double weight = trapezoid * step;
    collision_total += weight * collision;
    feasibility_total += weight * (g - collision);

    // Most samples have no active penalty in some (often all) orders; a zero dg/dz_r
    // adds exactly nothing below, so it is skipped (crackle z_5 is read only for snap).
    double rate = 0.0;  // dg/dt at fixed coefficients
    for (int r = 0; r < kOrders; ++r) {
      if (grad[r].isZero(0.0)) continue;
      if (r + 1 == kOrders) z[kOrders].noalias() = coefficients.transpose() * basis[kOrders];
      cost_by_piece.noalias() += (weight * basis[r]) * grad[r].transpose();
      rate += grad[r].dot(z[r + 1]);
    }
    by_duration += trapezoid * (g / samples + step * fraction * rate);
  }
  cost_by_coefficients_.middleRows<kN>(kN * i) += cost_by_piece;
  collision_by_piece_(i) = collision_total;
  feasibility_by_piece_(i) = feasibility_total;
}

// g(z) = collision.weight * sum_b phi(required_b - E(c_b)) + feasibility(z), with
// c_b = x_L - d_b rho(a_L). dc_b/dx_L = I and dc_b/da_L = (d_b / l) J_l, J_l =
// FlatnessMap::cable_point_jacobian(a_L, 1) (symmetric: l (I - u u^T) / |a_L + g e_z|).
double TrajectoryCost::sample_penalty(const Eigen::Vector3d* z, Eigen::Vector3d* grad,
                                      double& collision) const {
  const FlatnessMap& map = feasibility_.flatness();
  const Eigen::Vector3d rho = map.cable_direction(z[2]);
  const double inverse_length = 1.0 / params_.system.cable_length;
  Eigen::Vector3d by_cable_fraction = Eigen::Vector3d::Zero();  // sum_b (d_b / l) dg/dc_b
  Eigen::Vector3d field_gradient;
  collision = 0.0;
  // Bubbles provably clear from the cable midpoint's clearance (header: Skipping).
  double midpoint_clearance = -std::numeric_limits<double>::infinity();
  if (skipping_) {
    midpoint_clearance = field_.distance(z[0] - (0.5 * params_.system.cable_length) * rho, field_gradient);
  }
  for (const Bubble& bubble : bubbles_) {
    if (midpoint_clearance >= bubble.skip_above) continue;
    const Eigen::Vector3d centre = WholeBodyBubbles::centre(bubble.shape, z[0], rho);
    const double clearance = field_.distance(centre, field_gradient);
    const SmoothedL1 phi =
        smoothed_l1(bubble.required_clearance - clearance, params_.collision.smoothing);
    if (phi.derivative == 0.0 && phi.value == 0.0) continue;
    collision += params_.collision.weight * phi.value;
    const Eigen::Vector3d by_centre = (-params_.collision.weight * phi.derivative) * field_gradient;
    grad[0] += by_centre;
    by_cable_fraction += (bubble.shape.distance_from_payload * inverse_length) * by_centre;
  }
  if (by_cable_fraction.squaredNorm() > 0.0) {
    grad[2].noalias() += map.cable_point_jacobian(z[2], 1.0) * by_cable_fraction;
  }

  PayloadDerivatives d;
  d.position = z[0];
  d.velocity = z[1];
  d.acceleration = z[2];
  d.jerk = z[3];
  d.snap = z[4];
  const double feasibility = feasibility_.evaluate(d, grad[1], grad[2], grad[3], grad[4]);
  return collision + feasibility;
}

}  // namespace autotrans::planner
