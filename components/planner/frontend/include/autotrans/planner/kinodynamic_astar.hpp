#pragma once
// Kinodynamic hybrid A* on the payload of a quadrotor-cable-payload system (AutoTrans
// section IV-D, after Zhou et al.'s Fast-Planner search), with whole-body collision checks.
//
// State: payload position p (m) and velocity v (m/s), ENU world frame. Input: constant
// payload acceleration u (m/s^2) held for the primitive duration tau, so each primitive is
//     p(t) = p + v t + u t^2 / 2,  v(t) = v + u t,  0 <= t <= tau.
// Inputs are the grid of `input_samples_per_axis`^3 points on [-a_max, a_max]^3 restricted to
// |u| <= a_max and u.z >= -g + tension_epsilon (cable stays taut). Every primitive keeps
// |v| <= v_max (|v(t)| is convex in t, so the end points decide).
// Cost (paper eq. (17), label equ:cost): C = integral |u|^2 dt + lambda_T T.
// Heuristic: heuristic_weight times the optimal cost of the unconstrained double-integrator
// OBVP to the goal at rest (double_integrator_obvp.hpp). Every path the search can return
// is a feasible input history of that unconstrained problem, so with heuristic_weight = 1
// the heuristic is admissible. With a guide (set_guide: geodesic distance G to the goal
// round the solids) the heuristic adds heuristic_weight * guide_weight * lambda_T *
// (G - |goal - p|) / v_max where G is finite and longer than the straight line:
// guide_weight times the least time a detour costs, which pulls the search out of dead
// ends the straight line leads into (not admissible).
// Goal test: every `shot_interval` expansions (and at the start node) the optimal OBVP cubic
// to the goal at rest is tried (then, if it broke only the dynamic limits, up to
// shot_retries slower ones); it is accepted only if it passes the same feasibility check
// as the primitives. The search ends on the first accepted shot.
// Feasibility of a segment (primitive or shot): |a| <= a_max, a.z >= -g + epsilon (both
// linear in t for a cubic, so checked at the end points), max |v| <= v_max (exact, from the
// roots of d|v|^2/dt), payload inside bounds (exact, per-axis extremes), and the whole-body
// bubbles (whole_body_bubbles.hpp) clear by safety_margin at samples spaced so that no body
// point moves more than max(check_spacing, its clearance excess) between samples (sphere
// tracing). Body-point speed is bounded by max|v| + l |jerk| / min|a + g e_z|
// (|d rho/dt| <= |jerk| / |a + g e_z|). On a 1-Lipschitz field (an exact distance) the
// clearance can drop between samples by at most check_spacing / 2, so a returned path keeps
// every body surface at least safety_margin - check_spacing / 2 from solids. The Esdf is
// not 1-Lipschitz (Esdf::kLipschitzBound = 1 + sqrt(3)): a step of its excess can take the
// field itself below the margin. What holds with it: the exact distance is 1-Lipschitz and
// the Esdf exceeds it by at most X = (3 sqrt(3) - 1)/2 h (esdf.hpp; solids and gaps resolved
// at resolution h, no solid unseen beyond the grid), so the bodies keep at least
// safety_margin - check_spacing / 2 - X from the real solids (X = 0.21 m at h = 0.1 m;
// measured Esdf errors are 0.06-0.14 m). X exceeds usual margins, so this guarantees
// nothing by itself: the independent check (planner/check, exact geometry) decides.
// Within a primitive rho is constant (u is); at primitive joints (and where a shot starts)
// rho jumps, which the quasi-static model accepts; with check_joint_swing the cable swept
// between the two directions about the payload must clear the obstacles too
// (joint_is_clear). The MINCO optimiser smooths the swing.
#include <chrono>
#include <concepts>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"
#include "autotrans/planner/geodesic_guide.hpp"
#include "autotrans/planner/kinodynamic_path.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {

struct KinodynamicAstarParams {
  double position_resolution = 0.2;  ///< m, edge of a position hash cell
  double velocity_resolution = 1.0;  ///< m/s, edge of a velocity hash cell
  double primitive_duration = 0.3;  ///< s, tau of every motion primitive
  int input_samples_per_axis = 5;    ///< samples of u per axis on [-a_max, a_max] (>= 2)
  /// Time weight lambda_T (the paper's rho_T / lambda) in C = int |u|^2 dt + lambda_T T,
  /// m^2/s^4 (so that lambda_T T has the units of the effort term, m^2/s^3).
  double lambda_T = 10.0;
  /// >= 1; 1 keeps the heuristic admissible, larger values search greedily (weighted A*,
  /// far fewer expansions, costlier paths; Fast-Planner uses 5). The first accepted shot
  /// ends the search either way, so no optimality is claimed for the returned path.
  double heuristic_weight = 5.0;
  /// >= 0, factor of the guide's detour term in the heuristic (used only with set_guide).
  double guide_weight = 1.0;
  int max_expansions = 50000;     ///< nodes popped before giving up
  int shot_interval = 3;          ///< try the analytic shot every this many expansions (>= 1)
  /// When the cost-optimal shot breaks only the dynamic limits, retry it up to this many
  /// times (>= 0), each time `shot_slowdown` (> 1) times longer.
  int shot_retries = 3;
  double shot_slowdown = 1.5;
  double v_max = 3.0;             ///< m/s, payload speed limit
  double a_max = 4.0;             ///< m/s^2, payload acceleration limit
  double tension_epsilon = 0.5;   ///< m/s^2, taut cable: u.z >= -gravity + tension_epsilon
  double gravity = 9.81;          ///< m/s^2
  double cable_length = 0.668;    ///< m
  double payload_radius = 0.12;   ///< m, sphere about x_L
  double quadrotor_radius = 0.18;  ///< m, sphere about x_Q
  double cable_bubble_radius = 0.05;  ///< m, largest radius of the spheres covering the cable
  double safety_margin = 0.1;     ///< m, clearance demanded beyond each bubble radius
  /// m, largest motion of any body point between two collision samples; keep it at most half
  /// the distance field's resolution (e.g. 0.05 m for a 0.1 m ESDF). Must be < 2 safety_margin.
  double check_spacing = 0.05;
  /// Also require the cable swept about the payload at every primitive joint (and where the
  /// shot starts), from the incoming to the outgoing input's direction, to clear the
  /// obstacles (joint_is_clear). Off (default): the cable may "jump" across a thin wall at
  /// a joint; every path found through the gap family's slot (0.70-0.90 m, below the
  /// hanging system) does so, sweeping 0.21-0.25 m into the wall. Such a path is still a
  /// useful seed (the optimiser turns it into a real swing when its collision weight is
  /// high enough), while with the check on constant-acceleration primitives find no
  /// crossing at all: no single primitive crosses the slot of gap-1-0 even at 0.02 m
  /// margin (brute force over start state, input and duration), and the search runs out
  /// of expansions.
  bool check_joint_swing = false;
  /// Swing inputs added to the grid: for each of `lean_input_steps` cable leans evenly
  /// spaced up to `lean_input_max_deg` from vertical and each of `lean_input_azimuths`
  /// horizontal directions, the two accelerations of the largest and the smallest
  /// magnitude that give that lean (cable direction = (u + g e_z)/|u + g e_z|) within
  /// |u| <= a_max and u.z >= -g + tension_epsilon. The grid's corners lean at most
  /// atan(a_max / (g - a_max)); a window lower than the hanging system in a thick wall
  /// needs more, held for a whole primitive. 0 azimuths: none.
  int lean_input_azimuths = 0;
  int lean_input_steps = 2;
  double lean_input_max_deg = 60.0;
  Eigen::Vector3d bounds_min{-10.0, -10.0, 0.0};  ///< m, search box for the payload position
  Eigen::Vector3d bounds_max{10.0, 10.0, 5.0};    ///< m

  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

enum class SearchStatus {
  kSuccess,
  kStartOutsideBounds,
  kGoalOutsideBounds,
  kStartInfeasible,   ///< start speed above v_max
  kStartInCollision,  ///< hanging system at the start touches the margin
  kGoalInCollision,   ///< hanging system at the goal (at rest) touches the margin
  kNoPathFound,       ///< open list exhausted or max_expansions reached
};

/// "success", "start in collision", "goal in collision", "goal outside bounds", ...
[[nodiscard]] const char* to_string(SearchStatus status);

struct KinodynamicAstarResult {
  SearchStatus status = SearchStatus::kNoPathFound;
  std::string message;  ///< human-readable reason, e.g. "no path found within 50000 expansions"
  KinodynamicPath path;  ///< empty unless status == kSuccess
  int expansions = 0;    ///< nodes popped and expanded
  int shots_tried = 0;   ///< analytic shots evaluated
  [[nodiscard]] bool ok() const { return status == SearchStatus::kSuccess; }
};

class KinodynamicAstar {
 public:
  /// Validates the parameters (std::invalid_argument naming the field).
  explicit KinodynamicAstar(const KinodynamicAstarParams& params);

  [[nodiscard]] const KinodynamicAstarParams& params() const { return params_; }
  [[nodiscard]] const WholeBodyBubbles& bubbles() const { return bubbles_; }
  /// The sampled inputs u (m/s^2), in expansion order.
  [[nodiscard]] const std::vector<Eigen::Vector3d>& inputs() const { return inputs_; }

  /// Searches from (start_position, start_velocity) to goal_position at rest. The start and
  /// goal configurations are checked with the cable hanging (a = 0). Node pools, the open
  /// list and the hash table are reused between calls (not thread-safe per instance).
  KinodynamicAstarResult search(const Eigen::Vector3d& start_position,
                                const Eigen::Vector3d& start_velocity,
                                const Eigen::Vector3d& goal_position, const DistanceField& field);

  /// Same, for any field type with `double distance(const Eigen::Vector3d&) const`.
  template <class Field>
    requires(!std::derived_from<Field, DistanceField>)
  KinodynamicAstarResult search(const Eigen::Vector3d& start_position,
                                const Eigen::Vector3d& start_velocity,
                                const Eigen::Vector3d& goal_position, const Field& field) {
    const DistanceFieldRef<Field> ref(field);
    return search(start_position, start_velocity, goal_position,
                  static_cast<const DistanceField&>(ref));
  }

  /// Wall-clock limit of the searches that follow (checked every 16 expansions; the
  /// default, time_point::max(), means none). A search that reaches it ends with
  /// kNoPathFound. Budgets in time make results depend on the machine; a lockstep
  /// participant leaves this unset so that its flights repeat.
  void set_deadline(std::chrono::steady_clock::time_point deadline) { deadline_ = deadline; }

  /// Guide for the heuristic (nullptr: none); must outlive the searches that use it.
  void set_guide(const GeodesicGuide* guide) { guide_ = guide; }

  /// heuristic_weight * (optimal unconstrained OBVP cost from (p, v) to goal at rest + the
  /// guide's detour term, see the file comment).
  [[nodiscard]] double heuristic(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                 const Eigen::Vector3d& goal) const;

  /// The feasibility check applied to every primitive and shot (see the file comment).
  [[nodiscard]] bool segment_is_feasible(const CubicSegment& segment,
                                         const DistanceField& field) const;

  /// True when the cable, swung about the payload at `payload_position` from the direction
  /// of input_before to that of input_after (great circle, payload fixed), keeps every
  /// bubble clear by safety_margin (sampled like segments). The quasi-static model changes
  /// the cable direction instantly where the input changes; without this test a thin wall
  /// could be crossed by the quadrotor "jumping" over it at a joint.
  [[nodiscard]] bool joint_is_clear(const Eigen::Vector3d& payload_position,
                                    const Eigen::Vector3d& input_before,
                                    const Eigen::Vector3d& input_after,
                                    const DistanceField& field) const;

 private:
  enum class SegmentCheck { kFeasible, kLimitViolated, kOutOfBounds, kCollision };
  [[nodiscard]] SegmentCheck check_segment(const CubicSegment& segment,
                                           const DistanceField& field) const;
  struct Node {
    Eigen::Vector3d position;
    Eigen::Vector3d velocity;
    Eigen::Vector3d input;  // u of the primitive from the parent
    double cost_to_come;
    std::int32_t parent;
    bool closed;
  };
  struct OpenEntry {
    double priority;      // f = g + h
    double cost_to_come;  // g at push time; a mismatch marks a stale entry
    std::int32_t node;
  };
  // Open-addressing map cell key -> node index; storage kept across searches.
  class CellTable {
   public:
    void reset();
    [[nodiscard]] std::int32_t find(std::uint64_t key) const;  // -1 when absent
    void insert(std::uint64_t key, std::int32_t node);

   private:
    void grow();
    std::vector<std::uint64_t> keys_;
    std::vector<std::int32_t> values_;
    std::size_t size_ = 0;
  };

  [[nodiscard]] bool in_bounds(const Eigen::Vector3d& position) const;
  [[nodiscard]] std::uint64_t cell_key(const Eigen::Vector3d& position,
                                       const Eigen::Vector3d& velocity) const;
  [[nodiscard]] double max_speed(const CubicSegment& segment) const;
  [[nodiscard]] bool payload_stays_in_bounds(const CubicSegment& segment) const;
  [[nodiscard]] KinodynamicPath build_path(std::int32_t last_node, const CubicSegment& shot) const;
  void push_open(std::int32_t node, const Eigen::Vector3d& goal);

  KinodynamicAstarParams params_;
  const GeodesicGuide* guide_ = nullptr;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  WholeBodyBubbles bubbles_;
  std::vector<Eigen::Vector3d> inputs_;
  Eigen::Vector3i position_cells_;
  int velocity_cells_ = 0;

  std::vector<Node> nodes_;
  std::vector<OpenEntry> open_;
  CellTable cells_;
};

}  // namespace autotrans::planner
