#include "autotrans/planner/penalties.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace autotrans::planner {

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& rule, double value) {
  throw std::invalid_argument(field + " must be " + rule + ", got " + std::to_string(value));
}

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok || !std::isfinite(value)) fail(field, rule, value);
}

void validate_term(const PenaltyTerm& term, const std::string& name) {
  require(term.weight >= 0.0, "FeasibilityWeights." + name + ".weight", ">= 0", term.weight);
  require(term.smoothing > 0.0, "FeasibilityWeights." + name + ".smoothing", "> 0",
          term.smoothing);
}

// weight * phi(violation) into `value`; returns weight * dphi/d(violation).
double penalise(const PenaltyTerm& term, double violation, double& value) {
  const SmoothedL1 phi = smoothed_l1(violation, term.smoothing);
  value += term.weight * phi.value;
  return term.weight * phi.derivative;
}

// Penalises |x| - limit; adds the gradient (x / |x|) dphi to `grad`.
void penalise_norm(const PenaltyTerm& term, const Eigen::Vector3d& x, double limit, double& value,
                   Eigen::Vector3d& grad) {
  const double norm = x.norm();
  const double slope = penalise(term, norm - limit, value);
  if (slope != 0.0 && norm > 0.0) grad += (slope / norm) * x;
}

}  // namespace

SmoothedL1 smoothed_l1(double violation, double smoothing) {
  SmoothedL1 out;
  if (violation <= 0.0) return out;
  if (violation >= smoothing) {
    out.value = violation - 0.5 * smoothing;
    out.derivative = 1.0;
    return out;
  }
  // phi = x^3/mu^2 - x^4/(2 mu^3), phi' = 3 x^2/mu^2 - 2 x^3/mu^3.
  const double ratio = violation / smoothing;
  const double ratio_sq = ratio * ratio;
  out.value = violation * ratio_sq * (1.0 - 0.5 * ratio);
  out.derivative = ratio_sq * (3.0 - 2.0 * ratio);
  return out;
}

void FeasibilityLimits::validate() const {
  require(thrust_min >= 0.0, "FeasibilityLimits.thrust_min", ">= 0", thrust_min);
  require(thrust_max > thrust_min, "FeasibilityLimits.thrust_max", "> thrust_min", thrust_max);
  require(max_tilt > 0.0 && max_tilt < std::numbers::pi, "FeasibilityLimits.max_tilt",
          "in (0, pi) rad", max_tilt);
  require(max_speed > 0.0, "FeasibilityLimits.max_speed", "> 0", max_speed);
  require(max_acceleration > 0.0, "FeasibilityLimits.max_acceleration", "> 0", max_acceleration);
  require(taut_margin >= 0.0, "FeasibilityLimits.taut_margin", ">= 0", taut_margin);
}

void FeasibilityWeights::validate() const {
  validate_term(thrust, "thrust");
  validate_term(tilt, "tilt");
  validate_term(speed, "speed");
  validate_term(acceleration, "acceleration");
  validate_term(cable_taut, "cable_taut");
}

FeasibilityPenalty::FeasibilityPenalty(const SystemParams& params, const FeasibilityLimits& limits,
                                       const FeasibilityWeights& weights)
    : map_(params), limits_(limits), weights_(weights), cos_max_tilt_(std::cos(limits.max_tilt)) {
  limits_.validate();
  weights_.validate();
}

void FeasibilityPenalty::accumulate(const PayloadDerivatives& d, FeasibilityTerms& terms,
                                    Eigen::Vector3d& grad_velocity,
                                    Eigen::Vector3d& grad_acceleration, Eigen::Vector3d& grad_jerk,
                                    Eigen::Vector3d& grad_snap) const {
  // Thrust magnitude and tilt act on F = f R e_z (eq. (14)); their gradient dL/dF
  // is pulled back to (a_L, j_L, s_L) through FlatnessMap::backward.
  const Eigen::Vector3d thrust = map_.thrust_vector(d.acceleration, d.jerk, d.snap);
  const double thrust_norm = thrust.norm();
  FlatStateGradient upstream;
  if (thrust_norm > 0.0) {
    const Eigen::Vector3d thrust_dir = thrust / thrust_norm;  // d|F|/dF
    const double slope_upper =
        penalise(weights_.thrust, thrust_norm - limits_.thrust_max, terms.thrust);
    const double slope_lower =
        penalise(weights_.thrust, limits_.thrust_min - thrust_norm, terms.thrust);
    upstream.thrust_vector += (slope_upper - slope_lower) * thrust_dir;

    // cos(tilt) = F.z / |F|; d cos / dF = (e_z - cos(tilt) F/|F|) / |F|.
    const double cos_tilt = thrust_dir.z();
    const double slope_tilt = penalise(weights_.tilt, cos_max_tilt_ - cos_tilt, terms.tilt);
    if (slope_tilt != 0.0) {
      upstream.thrust_vector -=
          (slope_tilt / thrust_norm) * (Eigen::Vector3d::UnitZ() - cos_tilt * thrust_dir);
    }
  } else {
    // Zero thrust: violates the lower bound (and the tilt has no direction); value only.
    penalise(weights_.thrust, limits_.thrust_min, terms.thrust);
  }
  if (!upstream.thrust_vector.isZero(0.0)) {
    PayloadGradient pulled;
    map_.backward(d, upstream, pulled);
    grad_acceleration += pulled.acceleration;
    grad_jerk += pulled.jerk;
    grad_snap += pulled.snap;
  }

  penalise_norm(weights_.speed, d.velocity, limits_.max_speed, terms.speed, grad_velocity);
  penalise_norm(weights_.acceleration, d.acceleration, limits_.max_acceleration,
                terms.acceleration, grad_acceleration);

  // Cable taut: a_L.z >= -g + margin (eq. (21)).
  const double taut_violation = -map_.params().gravity + limits_.taut_margin - d.acceleration.z();
  grad_acceleration.z() -= penalise(weights_.cable_taut, taut_violation, terms.cable_taut);
}

double FeasibilityPenalty::evaluate(const PayloadDerivatives& d, Eigen::Vector3d& grad_velocity,
                                    Eigen::Vector3d& grad_acceleration,
                                    Eigen::Vector3d& grad_jerk, Eigen::Vector3d& grad_snap) const {
  FeasibilityTerms terms;
  accumulate(d, terms, grad_velocity, grad_acceleration, grad_jerk, grad_snap);
  return terms.total();
}

FeasibilityTerms FeasibilityPenalty::terms(const PayloadDerivatives& d) const {
  FeasibilityTerms terms;
  Eigen::Vector3d unused_v, unused_a, unused_j, unused_s;
  unused_v.setZero();
  unused_a.setZero();
  unused_j.setZero();
  unused_s.setZero();
  accumulate(d, terms, unused_v, unused_a, unused_j, unused_s);
  return terms;
}

}  // namespace autotrans::planner
