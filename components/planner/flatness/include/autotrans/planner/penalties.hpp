#pragma once
// Dynamic-feasibility penalties of the planner (AutoTrans section III-C, eqs. (17)-(21),
// integrated in eq. (22)), evaluated at one sample of the payload trajectory, with
// their analytic gradient with respect to the payload derivatives.
//
// Each constraint is written as a violation c(z) (<= 0 when satisfied, in the units
// given below) and penalised by weight * phi(c; mu), phi the C2 smoothed L1 below.
// Violations (linear in the limited quantity, so the smoothing width is in its units):
//   thrust upper   c = |F| - thrust_max                      N
//   thrust lower   c = thrust_min - |F|                      N
//   tilt           c = cos(max_tilt) - F.z / |F|             1 (cosine)     eq. (18)
//   speed          c = |v_L| - max_speed                     m/s            eq. (19)
//   acceleration   c = |a_L| - max_acceleration              m/s^2          eq. (19)
//   cable taut     c = (-g + taut_margin) - a_L.z            m/s^2          eq. (21)
// with F = f R e_z the thrust vector of FlatnessMap (depends on a_L, j_L, s_L).
#include <Eigen/Core>
#include <numbers>

#include "autotrans/planner/flatness.hpp"

namespace autotrans::planner {

// phi(x; mu), the C2 smoothed L1 penalty of a violation x with smoothing width mu > 0:
//   phi(x) = 0                              x <= 0
//          = x^3 / mu^2 - x^4 / (2 mu^3)     0 < x < mu
//          = x - mu / 2                      x >= mu
// Value, first and second derivative are continuous at x = 0 (0, 0, 0) and at x = mu
// (mu/2, 1, 0); phi is exact L1 (shifted by mu/2) beyond mu.
struct SmoothedL1 {
  double value = 0.0;       // phi(x)
  double derivative = 0.0;  // dphi/dx
};
SmoothedL1 smoothed_l1(double violation, double smoothing);

// Limits of the default vehicle of specs/scenario-v1.md.
struct FeasibilityLimits {
  double thrust_min = 0.5;                        // N, collective thrust lower bound
  double thrust_max = 40.0;                       // N, collective thrust upper bound
  double max_tilt = 60.0 * std::numbers::pi / 180.0;  // rad, thrust axis from +z
  double max_speed = 3.0;                         // m/s, payload speed
  double max_acceleration = 4.0;                  // m/s^2, payload acceleration
  double taut_margin = 0.5;                       // m/s^2, require a_L.z >= -g + taut_margin
  // Throws std::invalid_argument naming the field: all finite, 0 <= thrust_min <
  // thrust_max, 0 < max_tilt < pi, max_speed, max_acceleration > 0, taut_margin >= 0.
  void validate() const;
};

// Weight (>= 0, dimensionless multiplier of phi) and smoothing width mu (> 0, in the
// violation's units) of one penalty term.
struct PenaltyTerm {
  double weight = 1.0;
  double smoothing = 0.1;
};

struct FeasibilityWeights {
  PenaltyTerm thrust{1.0, 0.1};         // both thrust bounds; mu in N
  PenaltyTerm tilt{1.0, 0.01};          // mu in cosine units
  PenaltyTerm speed{1.0, 0.05};         // mu in m/s
  PenaltyTerm acceleration{1.0, 0.05};  // mu in m/s^2
  PenaltyTerm cable_taut{1.0, 0.05};    // mu in m/s^2
  // Throws std::invalid_argument naming the field (e.g. "FeasibilityWeights.tilt.smoothing").
  void validate() const;
};

// Weighted penalty of each term at one sample.
struct FeasibilityTerms {
  double thrust = 0.0;  // upper + lower bound
  double tilt = 0.0;
  double speed = 0.0;
  double acceleration = 0.0;
  double cable_taut = 0.0;
  double total() const { return thrust + tilt + speed + acceleration + cable_taut; }
};

// The sum of all weighted feasibility penalties at one trajectory sample. Allocation-
// free and const (shareable between threads).
class FeasibilityPenalty {
 public:
  // Validates all three inputs.
  FeasibilityPenalty(const SystemParams& params, const FeasibilityLimits& limits,
                     const FeasibilityWeights& weights);

  // Returns the total weighted penalty and ADDS its gradient with respect to the
  // payload velocity, acceleration, jerk and snap to the four references (the
  // penalty does not depend on the position; d.crackle and yaw are not read).
  double evaluate(const PayloadDerivatives& d, Eigen::Vector3d& grad_velocity,
                  Eigen::Vector3d& grad_acceleration, Eigen::Vector3d& grad_jerk,
                  Eigen::Vector3d& grad_snap) const;

  // The weighted penalty per term (no gradient); terms(d).total() == evaluate(d, ...).
  FeasibilityTerms terms(const PayloadDerivatives& d) const;

  const FlatnessMap& flatness() const { return map_; }
  const FeasibilityLimits& limits() const { return limits_; }
  const FeasibilityWeights& weights() const { return weights_; }

 private:
  // Fills `terms` and adds the gradient; shared by evaluate() and terms().
  void accumulate(const PayloadDerivatives& d, FeasibilityTerms& terms,
                  Eigen::Vector3d& grad_velocity, Eigen::Vector3d& grad_acceleration,
                  Eigen::Vector3d& grad_jerk, Eigen::Vector3d& grad_snap) const;

  FlatnessMap map_;
  FeasibilityLimits limits_;
  FeasibilityWeights weights_;
  double cos_max_tilt_;
};

}  // namespace autotrans::planner
