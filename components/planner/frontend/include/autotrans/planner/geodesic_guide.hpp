#pragma once
// Geodesic distance to the goal for the payload point, on a coarse voxel grid: a guide
// for the kinodynamic search's heuristic where the straight line to the goal leads into
// a wall (a door into a room, a detour round a wall, the one slot of a wall).
//
// Grid: centres spaced `resolution` over the box [lo, hi] (ENU world frame, m). A centre
// is traversable when the field's distance there is at least `min_clearance`. Moves go
// to the 26 neighbours, with Euclidean length (h, h sqrt 2, h sqrt 3), and a move of
// length s is allowed only when both ends have distance >= s / 2: every point of the
// move then lies within s / 2 of an end, so a 1-Lipschitz field keeps the move out of
// solids (no cutting through a wall thinner than a cell). Distances are Dijkstra's from
// the goal's nearest centre, on move lengths rounded to 1/16 of a cell (at most 1.6 %
// long) so that a bucket queue replaces the heap.
//
// distance(p) is the least (value + |p - centre|) over the eight centres around p,
// +infinity when none is reachable (or p is outside the grid). It approximates the shortest payload path length
// (m), overestimating by at most about 8 % (26-neighbour grid paths) plus one cell;
// it is a heuristic, not a bound.
//
// build() allocates the grid (reused across builds of the same size); queries are const
// and allocate nothing.
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"

namespace autotrans::planner {

struct GeodesicGuideParams {
  double resolution = 0.3;     ///< m, cell edge (> 0)
  double margin = 3.0;         ///< m, the grid covers the start-goal box grown by this (>= 0)
  double min_clearance = 0.125;  ///< m, of a traversable centre (>= 0)
  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

class GeodesicGuide {
 public:
  /// Builds the grid over [lo, hi] and runs Dijkstra from `goal` (clamped into the box).
  /// Throws std::invalid_argument when the box is empty or not finite, or params are invalid.
  void build(const DistanceField& field, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
             const Eigen::Vector3d& goal, const GeodesicGuideParams& params);

  /// Geodesic distance from p to the goal, m; +infinity if unreachable or outside the grid.
  [[nodiscard]] double distance(const Eigen::Vector3d& p) const;

  [[nodiscard]] bool empty() const { return values_.empty(); }
  [[nodiscard]] const Eigen::Vector3i& size() const { return size_; }
  /// Cells whose distance is finite.
  [[nodiscard]] int reachable_cells() const { return reachable_; }

 private:
  [[nodiscard]] Eigen::Vector3d centre(std::int64_t cell) const;

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // centre of cell (0, 0, 0)
  double resolution_ = 1.0;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  static constexpr int kUnitsPerCell = 16;  // distance unit: resolution / 16
  static constexpr std::uint32_t kBuckets = 29;  // > the longest move (28 units)
  std::vector<float> clearance_;
  std::vector<std::uint32_t> values_;  // geodesic distance in units; max: unreached
  std::vector<std::vector<std::int32_t>> buckets_;  // Dial's circular bucket queue
  int reachable_ = 0;
};

}  // namespace autotrans::planner
