#pragma once
// A crossing segment for the first opening on the way to the goal that the hanging
// system cannot pass upright (a window lower than payload-to-quadrotor, a slot): the
// front end's second way to find a swing, beside the swing inputs of the search
// (KinodynamicAstarParams::lean_input_azimuths); docs/benchmarks.md compares them.
//
// The way: from `start`, steps of one guide cell to the neighbour (26 directions) with
// the least geodesic distance to the goal (GeodesicGuide), until the goal's cell. Along
// it, sampled every `probe_step`, the first run of points where the hanging system
// (cable straight down) is not clear by the search's safety margin is the opening; its
// centre c is the run's midpoint and d the horizontal direction of the way across it.
//
// The crossing: one constant-acceleration primitive of the payload (so one cable lean,
// cable direction (u + g e_z)/|u + g e_z|, eq. (5)) through c with horizontal velocity
// s d, p(t) = c + s d t + u t^2 / 2 for t in [-t_in, t_out], where t_in and t_out are the
// least times (steps of `time_step`) at which the hanging system is clear again at the
// ends, so that a search can start from each end with the cable hanging. Candidates, in
// this order: payload heights from the lowest at which the payload sphere fits under c
// upward; speeds s; lean forward (the quadrotor ahead, accelerating) then backward; leans
// from vertical; for each lean the largest and then the smallest |u + g e_z| within
// |u| <= a_max and u_z >= -g + tension_epsilon. The first candidate whose primitive passes
// the search's own segment check (limits and whole-body bubbles, KinodynamicAstar::
// segment_is_feasible) is returned.
//
// A path through it: the part before it is found by the same search run backwards in
// time (time reversal keeps accelerations, hence cable leans, and flips velocities: a
// search from (p(-t_in), -v(-t_in)) to the start at rest, reversed, is a path from the
// start at rest to the crossing's entry); the part after it by a search from the exit
// state to the goal. See reversed_path().
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"
#include "autotrans/planner/geodesic_guide.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/planner/kinodynamic_path.hpp"

namespace autotrans::planner {

struct CrossingParams {
  double guide_resolution = 0.3;   ///< m, the guide's cell (the step of the way)
  double probe_step = 0.05;        ///< m, spacing of the upright checks along the way
  std::vector<double> heights = {0.0, 0.05, 0.1, 0.15, 0.2, 0.3};  ///< m above the lowest payload height
  std::vector<double> speeds = {0.6, 1.0, 1.4, 1.8, 2.2, 2.6};      ///< m/s through the opening
  std::vector<double> leans_deg = {30.0, 40.0, 50.0, 60.0, 70.0};  ///< cable lean from vertical
  double time_step = 0.025;        ///< s, of the end times' scan
  double max_half_duration = 0.6;  ///< s, longest t_in or t_out
  int max_way_steps = 2000;        ///< guide steps before giving up on the way
  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

struct Crossing {
  CubicSegment segment;          ///< the crossing primitive, from its entry to its exit
  Eigen::Vector3d opening;       ///< c, m
  Eigen::Vector3d direction;     ///< d, unit horizontal
  int candidates = 0;            ///< primitives checked
};

/// The crossing of the first opening on the guide's way from `start`, or nullopt when the
/// way has none (the system passes upright), the way does not reach the goal, or no
/// candidate passes. `search` supplies the limits, bubbles and segment check.
[[nodiscard]] std::optional<Crossing> find_crossing(const KinodynamicAstar& search, const GeodesicGuide& guide,
                                                    const Eigen::Vector3d& start, const DistanceField& field,
                                                    const CrossingParams& params);

/// The path run backwards in time: segment k of the result is segment (n - 1 - k) with
/// p'(t) = p(T - t), so velocities flip sign and accelerations (cable leans) stay.
[[nodiscard]] KinodynamicPath reversed_path(const KinodynamicPath& path);

}  // namespace autotrans::planner
