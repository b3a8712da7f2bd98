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

namespace octomap {
class OcTree;
}

namespace autotrans::planner {

class OctomapMap {
 public:
  OctomapMap();
  ~OctomapMap();

  // A full map replaces the tree; an incremental one (leaves that changed, free or
  // occupied) applies to base_version, which must be the current version. Returns the
  // reason when the update is refused (blob unreadable, resolution mismatch, wrong base);
  // the map is then unchanged.
  std::optional<std::string> apply(const std::vector<std::uint8_t>& blob, bool full, std::uint64_t version,
                                   std::uint64_t base_version);

  bool empty() const { return tree_ == nullptr; }
  std::uint64_t version() const { return version_; }
  std::size_t occupied_leaves() const;

  // Grid of edge `resolution` covering [lo, hi] with one voxel of wall beyond each face;
  // voxel corners on integer multiples of the resolution.
  void rasterize(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution, OccupancyGrid& grid) const;

 private:
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t version_ = 0;
};

// The tree as writeBinary writes it (tests and tools that play the mapper).
std::vector<std::uint8_t> octomap_blob(const octomap::OcTree& tree);

}  // namespace autotrans::planner
