// The occupied leaves of one OctoMap rasterised at the tree's finest resolution, for
// fast raycasts. World frame, metres.
//
// Every voxel stores its chessboard (L-infinity) distance k, in voxels, to the nearest
// occupied voxel (0: occupied), capped at 255: the cube of voxels within k - 1 of it
// is free. A ray walks the grid voxel by voxel (Amanatides & Woo 1987) where k <= 1
// and jumps to the exit of that free cube where k > 1 (empty-space skipping with a
// distance field, Cohen & Sheffer 1994 "proximity clouds"). The hit is the parameter
// at which the ray crosses into the first occupied voxel: exact for the union of the
// leaf cubes, whose faces lie on the grid planes.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "bvh.hpp"

namespace autotrans::scenario {

class VoxelGrid {
 public:
  // cubes: occupied leaves (edge a multiple of resolution, on one grid); not empty.
  VoxelGrid(const std::vector<Aabb>& cubes, double resolution);

  // First t in [0, t_max] at which o + t d is in an occupied voxel; false if none.
  bool raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, double& t_hit) const;

  const std::array<int, 3>& size() const { return size_; }
  // Chessboard distance of voxel (i, j, k) to the nearest occupied one, capped at 255.
  int free_distance(int i, int j, int k) const { return free_[index(i, j, k)]; }
  double resolution() const { return resolution_; }
  const Eigen::Vector3d& origin() const { return origin_; }

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(size_[1]) +
            static_cast<std::size_t>(j)) * static_cast<std::size_t>(size_[0]) +
           static_cast<std::size_t>(i);
  }

  Eigen::Vector3d origin_;  // world position of the grid's lowest corner
  double resolution_;
  double inv_resolution_;
  std::array<int, 3> size_;
  std::vector<std::uint8_t> free_;
};

// Chessboard distance transform in place: cells equal to 0 are occupied, others must
// hold 255 on entry; two raster passes over the 26-neighbourhood (exact for this
// metric, Rosenfeld & Pfaltz 1966). Exposed for tests.
void chessboard_distance_transform(std::vector<std::uint8_t>& cells, const std::array<int, 3>& size);

}  // namespace autotrans::scenario
