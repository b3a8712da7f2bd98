#pragma once
// The planner participant's distance field when the map comes from the mapper: an ESDF
// of the latest OctoMap over a local box (map_region of the payload positions that matter:
// the vehicle, the goal, the rest of the trajectory being flown), not over the whole
// planning bounds. The box's faces are walls (OctomapMap::rasterize), so the local field
// never reads more clearance than a whole-bounds one would: a plan in it stays in it.
// Rebuilt only when the map changed since the last build or the box needed is not inside
// the one built; `cover_whole` builds over all of the bounds (when a plan finds no path in
// the local box). World frame ENU, metres.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/trajectory.hpp"
#include "autotrans/scenario/scenario.hpp"

namespace autotrans::planner {

// The part of `bounds` the participant's ESDF covers when the map comes from the mapper:
// the box of the payload positions `points` (the vehicle, the goal, samples of the
// remaining trajectory), raised by the hanging system's height above the payload (cable
// and quadrotor sphere) and grown by `margin` on every side, clipped to `bounds`. The
// rasterised map counts everything outside it as occupied (OctomapMap::rasterize), so a
// trajectory planned in it stays in it, and an obstacle beyond it is never missed near
// it: conservative. Throws std::invalid_argument for no points or a non-finite one.
// hanging_height: m, the quadrotor sphere's top above the payload at rest (cable length +
// quadrotor radius).
scenario::Bounds map_region(const std::vector<Eigen::Vector3d>& points, double margin, double hanging_height,
                            const scenario::Bounds& bounds);

// True when `inner` lies in `outer` (closed boxes).
bool contains(const scenario::Bounds& outer, const scenario::Bounds& inner);

// The payload positions of `trajectory` from `from_time` to its end, every `step` s and
// at the end (what map_region needs of it).
std::vector<Eigen::Vector3d> sampled_positions(const PayloadTrajectory& trajectory, double from_time,
                                               double step = 0.1);

class MapField {
 public:
  // margin: m, > 0, and hanging_height: m, >= 0 (map_region); throws std::invalid_argument
  // otherwise.
  MapField(const scenario::Bounds& bounds, double margin, double hanging_height, const EsdfParams& esdf);

  // The map got a newer version: the next cover rebuilds.
  void map_changed() { stale_ = true; }

  // Makes the field cover map_region(points) (all of the bounds when points is empty),
  // rebuilding from `map` when stale or too small. True when it rebuilt. `map` must not
  // be empty.
  bool cover(const OctomapMap& map, const std::vector<Eigen::Vector3d>& points);
  bool cover_whole(const OctomapMap& map) { return cover(map, {}); }

  bool ready() const { return esdf_ != nullptr; }
  const Esdf& esdf() const;  // throws std::logic_error before the first cover
  const scenario::Bounds& region() const { return region_; }
  bool whole() const { return ready() && region_ == bounds_; }
  double build_ms() const { return build_ms_; }  // wall time of the last rebuild
  int builds() const { return builds_; }

 private:
  scenario::Bounds bounds_;
  double margin_;
  double hanging_height_;
  EsdfParams esdf_params_;
  scenario::Bounds region_;
  std::unique_ptr<Esdf> esdf_;
  OccupancyGrid grid_;
  bool stale_ = true;
  double build_ms_ = 0.0;
  int builds_ = 0;
};

}  // namespace autotrans::planner
