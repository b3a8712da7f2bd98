#pragma once
// Geodesic distance to the goal for the payload point, on a coarse voxel grid: a guide
// for the kinodynamic search's heuristic where the straight line to the goal leads into
// a wall (a door into a room, a detour round a wall, the one slot of a wall).
//
// Grid: centres spaced `resolution` over the box [lo, hi] (ENU world frame, m). The
// guided body is a set of points at heights h_k above the centre c with clearances r_k
// (`body`; empty: the single point (0, min_clearance)). A centre is traversable when the
// field's distance at every c + h_k e_z is at least r_k. Moves go to the 26 neighbours,
// with Euclidean length (h, h sqrt 2, h sqrt 3), and a move of length s is allowed only
// when at both ends every body point has distance >= s / 2: every point a body point
// sweeps then lies within s / 2 of an end, so a 1-Lipschitz field keeps the move out of
// solids (no cutting through a wall thinner than a cell). With the hanging system as the
// body (payload, cable and quadrotor stacked along +z) the guide follows ways the system
// passes without leaning; under a low shelf it fails where a payload-only guide leads. Distances are Dijkstra's from
// the goal's nearest centre, on move lengths rounded to 1/16 of a cell (at most 1.6 %
// long) so that a bucket queue replaces the heap.
//
// distance(p) is the least (value + |p - centre|) over the eight centres around p,
// +infinity when none is reachable (or p is outside the grid). It approximates the shortest payload path length
// (m), overestimating by at most about 8 % (26-neighbour grid paths) plus one cell;
// it is a heuristic, not a bound.
//
// build() allocates the grid (reused across builds of the same size); queries are const
// and allocate nothing. The storage has one blocked cell round the box, so Dijkstra's
// moves need no bounds tests.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"

namespace autotrans::planner {

/// A point of the guided body: `height` m above the cell centre, needing `clearance` m.
struct GuidePoint {
  double height = 0.0;
  double clearance = 0.0;
};

struct GeodesicGuideParams {
  double resolution = 0.3;     ///< m, cell edge (> 0)
  double margin = 3.0;         ///< m, the grid covers the start-goal box grown by this (>= 0)
  double min_clearance = 0.125;  ///< m, of a traversable centre (>= 0) when `body` is empty
  std::vector<GuidePoint> body;  ///< the guided body (finite heights, clearances >= 0)
  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class GeodesicGuide {
 public:
  /// Builds the grid over [lo, hi] and runs Dijkstra from `goal` (clamped into the box).
  /// Throws std::invalid_argument when the box is empty or not finite, or params are invalid.
  void build(const DistanceField& field, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
             const Eigen::Vector3d& goal, const GeodesicGuideParams& params);

  /// Runs Dijkstra again as if `body` had been the single point (0, min_clearance), on the
  /// distances build() already sampled at the centres (no field query). For a body that
  /// does not reach the start: the payload-only guide costs one more Dijkstra, not a build.
  void use_single_point(double min_clearance);

  /// Geodesic distance from p to the goal, m; +infinity if unreachable or outside the grid.
  [[nodiscard]] double distance(const Eigen::Vector3d& p) const;

  [[nodiscard]] bool empty() const { return values_.empty(); }
  [[nodiscard]] const Eigen::Vector3i& size() const { return size_; }
  /// Cells whose distance is finite.
  [[nodiscard]] int reachable_cells() const { return reachable_; }

 private:
  [[nodiscard]] std::size_t index(int x, int y, int z) const;  // of a grid cell in the padded storage
  void propagate();  // Dijkstra from goal_index_ over excess_ / lowest_ into values_

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // centre of cell (0, 0, 0)
  double resolution_ = 1.0;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i padded_ = Eigen::Vector3i::Zero();  // size_ + 2: one blocked cell round the box
  static constexpr int kUnitsPerCell = 16;  // distance unit: resolution / 16
  static constexpr std::uint32_t kBuckets = 29;  // > the longest move (28 units)
  Eigen::Vector3i goal_index_ = Eigen::Vector3i::Zero();
  std::vector<float> centre_distance_;  // field distance at each centre, m
  std::vector<float> excess_;  // min over body points of distance - clearance, m
  std::vector<float> lowest_;  // min over body points of distance, m
  std::vector<std::uint32_t> values_;  // geodesic distance in units; max: unreached
  std::vector<std::vector<std::int32_t>> buckets_;  // Dial's circular bucket queue
  int reachable_ = 0;
};

}  // namespace autotrans::planner
