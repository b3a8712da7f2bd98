#pragma once
// The cost of the AutoTrans spatio-temporal trajectory optimisation (paper section IV,
// eq. (23)) as a function of the unconstrained decision vector, with its exact gradient.
// World frame ENU (z up, gravity -z), SI units.
//
// Decision vector x (size 3(M-1) + M) for M MINCO pieces:
//   x[0 .. 3(M-1))      interior points q_1..q_{M-1} of the payload path, m, xyz per point
//   x[3(M-1) .. end)    virtual times tau_i, T_i = duration_from_virtual(tau_i) (virtual_time.hpp)
// The payload trajectory is the MINCO (s = 4) spline through q with durations T and the
// fixed head/tail states. Cost:
//   J = energy_weight * sum_i int_0^{T_i} |snap|^2 dt           (MINCO closed form)
//     + time_weight * sum_i T_i                                  (rho_T)
//     + sum_i (T_i / K) sum_{j=0..K} w_j  g(z(t_j)),  t_j = (j / K) T_i
// with the trapezoid weights w_0 = w_K = 1/2, w_j = 1 otherwise (K = samples_per_piece
// intervals per piece, so K + 1 samples; piece ends are shared in time but each piece
// keeps its own half weights, so the sum is the composite trapezoid rule over the whole
// trajectory). z(t) = (x_L, v_L, a_L, j_L, s_L) and the per-sample penalty is
//   g(z) = collision.weight * sum_bubbles phi(radius_b + safety_margin - E(centre_b); mu)
//        + FeasibilityPenalty(z)                     (thrust, tilt, speed, acceleration, taut)
// phi the C2 smoothed L1 of penalties.hpp, E the clearance field (an ESDF).
//
// Whole-body bubbles (paper eq. (16)): centre_b = x_L - d_b rho(a_L), d_b the distance
// along the cable from the payload: the payload sphere (d = 0, r_L), the quadrotor sphere
// (d = l, r_Q, i.e. x_Q = x_L - l rho) and cable spheres at spacing l/n with radius l/(2n),
// n = ceil(l / (2 cable_bubble_radius)) (WholeBodyBubbles of the front end). Every point of
// the cable segment lies within l/(2n) of a cable-sphere centre (or inside an end sphere),
// and the exact distance sd is 1-Lipschitz, so sd(centre_b) >= radius_b + margin for every
// bubble implies that the whole segment keeps a clearance >= margin (and so do both
// spheres). E is not 1-Lipschitz (Esdf: slopes up to sqrt(3) in its grid,
// Esdf::kLipschitzBound = 1 + sqrt(3) overall), but it exceeds sd by at most
// X = (3 sqrt(3) - 1)/2 h (esdf.hpp, geometry resolved at resolution h), so
// E(centre_b) >= radius_b + margin gives a clearance >= margin - X. The penalty only pushes
// towards that; the independent check (planner/check, exact geometry) decides validity.
//
// Skipping (exact): with L the field's Lipschitz bound (Esdf::kLipschitzBound for the
// Esdf, not 1) and c_m = x_L - (l/2) rho the cable's midpoint, E(c_b) >= E(c_m) -
// L |d_b - l/2|, so bubble b has phi = 0 (value and derivative) whenever
// E(c_m) >= radius_b + margin + L |d_b - l/2|; such bubbles are not queried. Far from
// solids one query replaces all of them; cost and gradient are the same to the last bit
// as without skipping (tested).
//
// Gradient (derived in trajectory_cost.cpp): per sample, dg/dz from the penalties; then
//   dJ/dc_i  += (T_i/K) w_j sum_{r=0..4} beta_r(t_j) (dg/dz_r)^T        beta_r = d^r/dt^r (1, t, .., t^7)
//   dJ/dT_i  += (w_j/K) g + (T_i/K) w_j (j/K) sum_{r=0..4} (dg/dz_r) . z_{r+1}(t_j)
// (the second term is the motion of the sample time t_j = (j/K) T_i: dz_r/dT_i = z_{r+1} j/K,
// which needs the crackle z_5 for the snap-dependent thrust); Minco::propagate_gradient maps
// (dJ/dc, dJ/dT) to (dJ/dq, dJ/dT), and dJ/dtau_i = dJ/dT_i dT_i/dtau_i.
//
// Threads (params.threads > 1): the pieces' quadratures are spread over a ParallelFor
// team; each piece writes only its own rows and totals, which are summed in piece order,
// so cost and gradient are the same bits for every thread count (tested).
//
// operator() allocates nothing once set_boundary() has sized the workspaces.
#include <Eigen/Core>

#include <limits>
#include <memory>
#include <vector>

#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/minco.hpp"
#include "autotrans/planner/penalties.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::optim {
class ParallelFor;  // optim/parallel_for.hpp: only the cost's source needs the threads
}  // namespace autotrans::optim

namespace autotrans::planner {

// Signed clearance to the nearest solid, m (> 0 free), and its gradient. distance() must
// be safe to call from several threads at once (TrajectoryCostParams::threads).
class ClearanceField {
 public:
  virtual ~ClearanceField() = default;
  virtual double distance(const Eigen::Vector3d& point, Eigen::Vector3d& gradient) const = 0;
  // L with |distance(p) - distance(q)| <= L |p - q| everywhere, or +infinity when
  // unknown. The cost uses it to skip bubbles that provably have zero penalty.
  virtual double lipschitz_bound() const { return std::numeric_limits<double>::infinity(); }
};

// Non-owning adapter for any Field with `double distance(const Vector3d&, Vector3d&) const`
// (for example Esdf); forwards Field::kLipschitzBound when the field declares one.
template <class Field>
class ClearanceFieldRef final : public ClearanceField {
 public:
  explicit ClearanceFieldRef(const Field& field) : field_(field) {}
  double distance(const Eigen::Vector3d& point, Eigen::Vector3d& gradient) const override {
    return field_.distance(point, gradient);
  }
  double lipschitz_bound() const override {
    if constexpr (requires { Field::kLipschitzBound; }) {
      return Field::kLipschitzBound;
    } else {
      return ClearanceField::lipschitz_bound();
    }
  }

 private:
  const Field& field_;
};

struct TrajectoryCostParams {
  double energy_weight = 1.0;     // multiplies the snap energy (m^2/s^7), >= 0
  double time_weight = 500.0;     // rho_T, cost per second of total duration, >= 0
  int samples_per_piece = 16;     // K, quadrature intervals per piece, >= 1
  // Collision: weight per (m of violation x s), smoothing mu in m.
  PenaltyTerm collision{1.0e4, 0.05};
  double safety_margin = 0.1;        // m, clearance demanded beyond each bubble radius, >= 0
  double payload_radius = 0.12;      // m, r_L
  double quadrotor_radius = 0.18;    // m, r_Q
  double cable_bubble_radius = 0.05; // m, largest radius of a cable sphere, > 0
  SystemParams system;               // masses, cable length, gravity
  FeasibilityLimits limits;          // limits the penalties enforce
  FeasibilityWeights feasibility{{1.0e4, 0.1}, {1.0e4, 0.01}, {1.0e4, 0.05}, {1.0e4, 0.05},
                                 {1.0e4, 0.05}};
  int threads = 1;                   // threads evaluating the pieces' quadratures, 1..64
  // Throws std::invalid_argument naming the field ("TrajectoryCostParams.time_weight").
  void validate() const;
};

// The cost terms at the last evaluation (each already weighted).
struct CostBreakdown {
  double energy = 0.0;
  double time = 0.0;
  double collision = 0.0;
  double feasibility = 0.0;
  double total() const { return energy + time + collision + feasibility; }
};

class TrajectoryCost {
 public:
  // Keeps a reference to `field`, which must outlive the cost. Validates params.
  TrajectoryCost(const TrajectoryCostParams& params, const ClearanceField& field);
  ~TrajectoryCost();  // stops the helper threads, if any
  TrajectoryCost(const TrajectoryCost&) = delete;
  TrajectoryCost& operator=(const TrajectoryCost&) = delete;

  // Head and tail states (columns position, velocity, acceleration, jerk) and the piece
  // count M >= 1; sizes the workspaces (allocates).
  void set_boundary(const BoundaryState& head, const BoundaryState& tail, int pieces);
  int pieces() const { return minco_.pieces(); }
  int dimension() const { return 4 * minco_.pieces() - 3; }

  // x from interior points (3 x (M-1), m) and durations (M, s, > 0); x is resized.
  void pack(const Eigen::Matrix3Xd& points, const Eigen::VectorXd& durations,
            Eigen::VectorXd& x) const;

  // J(x); writes dJ/dx into gradient (resized to dimension(), no allocation if sized).
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& gradient);

  // State after the last operator() call.
  const Minco& minco() const { return minco_; }
  const Eigen::Matrix3Xd& points() const { return points_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  const CostBreakdown& breakdown() const { return breakdown_; }
  const TrajectoryCostParams& params() const { return params_; }

 private:
  // Penalty g at one sample; adds dg/dz_r (r = 0..4) to grad[r].
  double sample_penalty(const Eigen::Vector3d* z, Eigen::Vector3d* grad, double& collision) const;
  // Adds the quadrature of g over every piece to cost_by_coefficients_/cost_by_durations_.
  void accumulate_penalties();
  // The same for piece i alone: writes its rows, its duration entry and its totals only.
  void accumulate_piece(int i);

  struct Bubble {
    WholeBodyBubbles::Bubble shape;  // distance along the cable from the payload, radius (m)
    double required_clearance;       // radius + safety margin, m
    double skip_above;               // no penalty when E(cable midpoint) >= this, m
  };

  TrajectoryCostParams params_;
  const ClearanceField& field_;
  FeasibilityPenalty feasibility_;
  std::vector<Bubble> bubbles_;
  bool skipping_ = false;  // the field has a finite Lipschitz bound
  Minco minco_;
  Eigen::Matrix3Xd points_;
  Eigen::VectorXd durations_;
  Eigen::MatrixX3d cost_by_coefficients_;
  Eigen::VectorXd cost_by_durations_;
  Eigen::VectorXd collision_by_piece_;    // weighted collision quadrature of each piece
  Eigen::VectorXd feasibility_by_piece_;  // weighted feasibility quadrature of each piece
  std::unique_ptr<optim::ParallelFor> workers_;  // null with one thread
  Eigen::Matrix3Xd total_by_points_;
  Eigen::VectorXd total_by_durations_;
  CostBreakdown breakdown_;
};

}  // namespace autotrans::planner
