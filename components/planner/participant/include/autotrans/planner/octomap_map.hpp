#pragma once
// The mapper's map as the planner sees it: MapUpdate samples (OctoMap binary blobs,
// octomap::OcTree::writeBinary) applied in version order, then rasterised into an
// OccupancyGrid over the planning region for the ESDF. World frame ENU, metres.
//
// Rasterisation (the rule of WorldOccupancy for leaf cubes): a voxel is occupied when its
// centre lies in an occupied leaf cube (closed), or, along an axis where a leaf covers no
// voxel centre, when it contains the middle of the leaf's extent; every voxel whose
// centre lies outside the region is occupied (the region's walls).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/occupancy_grid.hpp"
#include "autotrans/scenario/scenario.hpp"

namespace octomap {
class OcTree;
}

namespace autotrans::planner {

// What one update may make the map do. An incremental leaf replaces the base's value on
// every finest voxel it covers; a leaf near the root covers up to 2^48 of them (a 61-byte
// update whose root is one leaf), so only the voxels that touch `region` (the planning
// bounds: outside them everything counts as solid anyway) are set, and an update that
// would set more than `max_changed_voxels` of them is refused (a mapper sends a full map
// for a change that large). A full map costs at most its size: the octree's leaves do
// not overlap, so rasterising visits each voxel of the grid and each leaf once.
struct MapUpdateLimits {
  scenario::Bounds region{Eigen::Vector3d::Constant(-1e4), Eigen::Vector3d::Constant(1e4)};  // m
  double max_changed_voxels = 1 << 21;  // finest voxels one incremental update may set
};

class OctomapMap {
 public:
  OctomapMap();
  explicit OctomapMap(const MapUpdateLimits& limits);
  OctomapMap(OctomapMap&&) noexcept;
  OctomapMap& operator=(OctomapMap&&) noexcept;
  ~OctomapMap();

  // A full map replaces the tree; an incremental one (leaves that changed, free or
  // occupied) applies to base_version, which must be the current version. `resolution`
  // is the message's (MapUpdate.resolution), which the blob's must equal. Returns the
  // reason when the update is refused (blob unreadable, resolution other than the
  // message's or the base's, wrong base, more changed voxels than the limit); the map is
  // then unchanged.
  std::optional<std::string> apply(const std::vector<std::uint8_t>& blob, bool full, std::uint64_t version,
                                   std::uint64_t base_version, double resolution);

  bool empty() const { return tree_ == nullptr; }
  std::uint64_t version() const { return version_; }
  std::size_t occupied_leaves() const;

  // Grid of edge `resolution` covering [lo, hi] with one voxel of wall beyond each face;
  // voxel corners on integer multiples of the resolution.
  void rasterize(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution, OccupancyGrid& grid) const;

 private:
  MapUpdateLimits limits_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t version_ = 0;
};

// The tree as writeBinary writes it (tests and tools that play the mapper).
std::vector<std::uint8_t> octomap_blob(const octomap::OcTree& tree);

}  // namespace autotrans::planner
