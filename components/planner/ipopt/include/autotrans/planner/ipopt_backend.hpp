#pragma once
// Offline Ipopt backend of the AutoTrans planner: solves the same trajectory problem as
// the real-time L-BFGS planner, but with explicit inequality constraints at sample
// points instead of smoothed-L1 penalties, so that a real-time answer can be checked
// for feasibility and closeness to a local optimum.
//
// Decision variables (world frame ENU, SI units): the M - 1 interior points q_i [m] and
// the M piece durations T_i [s] of the s = 4, degree-7 MINCO payload trajectory of
// minco.hpp (head and tail states fixed). Problem:
//   minimise   J(q, T) + rho_T sum_i T_i           J = snap energy [m^2/s^7]
//   subject to c(q, T) <= 0 at every sample,       T_i >= min_duration
// Samples: samples_per_piece = K points per piece at local times t = T_i (j + 1/2) / K,
// j = 0..K-1 (midpoints of K equal sub-intervals; none sits on the fixed head or tail
// state, whose constraints the variables could not change). At each sample, with
// F = f R e_z the thrust vector of FlatnessMap (flatness.hpp) and the violation forms of
// penalties.hpp, in this order:
//   0 thrust upper   |F| - thrust_max                      N
//   1 thrust lower   thrust_min - |F|                      N
//   2 tilt           cos(max_tilt) - F.z / |F|             1
//   3 speed          |v_L|^2 - max_speed^2                 m^2/s^2  (squared: smooth at v = 0)
//   4 acceleration   |a_L|^2 - max_acceleration^2          m^2/s^4
//   5 cable taut     (-g + taut_margin) - a_L.z            m/s^2
//   6 + b bubble b   radius_b + safety_margin - d(x_L - s_b l rho(a_L))     m
// where d is a C1 (Catmull-Rom tricubic) interpolant of the Esdf's voxel values, equal
// to Esdf::distance at the voxel centres: the trilinear Esdf::distance has gradient
// jumps at every voxel face, on which an active constraint stalls Ipopt.
// Then, for every bubble b and every two consecutive samples k, k + 1 (in time order,
// across piece joints), with centres c_k, c_k+1 and distances d_k, d_k+1, the chord
//   radius_b - (d_k + d_k+1 - |c_k+1 - c_k|) / 2                                    m
// (|.| read as sqrt(|.|^2 + (1e-4 m)^2)). A point of the straight chord lies within a of
// c_k and b of c_k+1 with a + b = |c_k+1 - c_k|, so a 1-Lipschitz d would be at least
// max(d_k - a, d_k+1 - b) >= (d_k + d_k+1 - |c_k+1 - c_k|) / 2 there. This d is not
// 1-Lipschitz (slope bounded by 1 + sqrt(3) * 1.5 * 1.25^2 ~ 5.1, measured 1.2), but the
// exact distance sd is, and d exceeds sd by at most X = ((sqrt(3) - 1/2) 1.25^3 + 2.15) h
// ~ 4.6 h (the Esdf's error at the voxel centres, esdf.hpp, through Catmull-Rom weights of
// absolute sum <= 1.25^3, plus the weights' error on a 1-Lipschitz function, <= 2.15 h;
// geometry resolved at h; measured 3.5 cm at h = 0.1 m; both bounds tested in
// ipopt_derivative_test.cpp). So the sphere swept along the chord reaches at most X into
// a solid; validity is decided by the independent check (planner/check, exact geometry).
// Without the chords a stretched piece put its samples 0.85 m apart on either side of a
// 0.15 m wall (gap-1-0) and passed through it. The margin is
// the samples' business: asking it along the chords too (the bound being conservative for
// long chords) made Ipopt's problem stricter than the penalised one in the clutter family
// (the L-BFGS answer 8 % cheaper than Ipopt's). When both samples keep the margin, the
// chord binds only if they are more than 2 safety_margin apart.
// Exact first derivatives (adjoint of MINCO, reverse mode of the flatness map, the
// interpolant's gradient); the Hessian is Ipopt's limited-memory quasi-Newton one.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/minco.hpp"
#include "autotrans/planner/penalties.hpp"

namespace autotrans::planner {

// One whole-body collision sphere on the cable: centre x_L - s l rho(a_L), s =
// cable_fraction in [0, 1] (0 payload, 1 quadrotor), radius [m] >= 0.
struct BubbleSpec {
  double cable_fraction;
  double radius;
};

struct IpoptProblem {
  BoundaryState head = BoundaryState::Zero();  // fixed p, v, a, j at the start
  BoundaryState tail = BoundaryState::Zero();  // and at the end
  Eigen::Matrix3Xd initial_points;   // 3 x (M-1) [m], initial guess of q
  Eigen::VectorXd initial_durations; // M [s], initial guess of T (> 0)
  SystemParams system;
  FeasibilityLimits limits;
  std::vector<BubbleSpec> bubbles;
  double safety_margin = 0.0;        // m, >= 0, added to every bubble radius
  double time_weight = 1.0;          // rho_T [m^2/s^8: cost per second of duration], >= 0
  int samples_per_piece = 16;        // K >= 1
  const Esdf* esdf = nullptr;        // not owned, must outlive the solve
  double min_duration = 0.02;        // s, > 0, lower bound of each T_i
  // Throws std::invalid_argument naming the field ("IpoptProblem.initial_durations", ...).
  void validate() const;
};

struct IpoptOptions {
  int max_iterations = 500;      // Ipopt max_iter, > 0
  double tolerance = 1e-6;       // Ipopt tol (scaled NLP error), > 0
  double max_cpu_seconds = 120;  // Ipopt max_cpu_time [s], > 0
  int print_level = 0;           // Ipopt print_level 0..12; 0 also suppresses the banner
  // Ipopt stops "at an acceptable level" after acceptable_iterations consecutive
  // iterates whose error is below acceptable_tolerance and whose relative objective
  // change is below acceptable_objective_change (the L-BFGS Hessian makes the last
  // digits of tol slow to reach in the flat directions of the duration split).
  double acceptable_tolerance = 1e-6;         // Ipopt acceptable_tol, > 0
  int acceptable_iterations = 15;             // Ipopt acceptable_iter, >= 0
  double acceptable_objective_change = 1e20;  // Ipopt acceptable_obj_change_tol, > 0
  // Throws std::invalid_argument naming the field ("IpoptOptions.tolerance", ...).
  void validate() const;
};

struct IpoptResult {
  // Status Solve_Succeeded or Solved_To_Acceptable_Level (the latter allows Ipopt's
  // acceptable_* tolerances: check max_violation).
  bool success = false;
  std::string status;            // Ipopt's ApplicationReturnStatus as text
  Eigen::Matrix3Xd points;       // 3 x (M-1) [m], final iterate
  Eigen::VectorXd durations;     // M [s], final iterate
  double cost = 0.0;             // J + rho_T sum T at the final iterate
  double energy = 0.0;           // J [m^2/s^7]
  double max_violation = 0.0;    // max(0, max_c c, max_i min_duration - T_i), constraint units
  int iterations = 0;            // Ipopt iterations
  double seconds = 0.0;          // wall-clock time of the solve
};

// Validates problem and options (std::invalid_argument naming the field), then solves.
// Ipopt failures are reported in the result (success false, status), not thrown.
IpoptResult solve_with_ipopt(const IpoptProblem& problem, const IpoptOptions& options = {});

}  // namespace autotrans::planner
