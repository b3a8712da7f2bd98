// A plain occupancy grid of cubic voxels, the input of the ESDF: what the mapper
// hands over for an OctoMap map, and what WorldOccupancy rasterises a scenario into.
// World frame (x forward, y left, z up), metres.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace autotrans::planner {

struct OccupancyGrid {
  // World position of the lowest corner of voxel (0, 0, 0), m. Voxel (i, j, k) is the
  // cube origin + [i, i + 1] x [j, j + 1] x [k, k + 1] * resolution; its centre is
  // origin + (i + 1/2, j + 1/2, k + 1/2) * resolution.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double resolution = 0.1;                     // voxel edge, m, > 0
  Eigen::Vector3i size = Eigen::Vector3i::Zero();  // voxels along x, y, z
  // nonzero: occupied, 0: free; index(i, j, k) = i + size.x * (j + size.y * k) (x fastest).
  std::vector<std::uint8_t> occupied;

  // Sets origin, resolution and size and makes every voxel free.
  void reset(const Eigen::Vector3d& new_origin, double new_resolution, const Eigen::Vector3i& new_size);

  std::size_t voxel_count() const {
    return static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()) *
           static_cast<std::size_t>(size.z());
  }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size.x()) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(k));
  }
  Eigen::Vector3d voxel_center(int i, int j, int k) const {
    return origin + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * resolution;
  }

  // Throws std::invalid_argument naming the field: origin not finite, resolution not
  // positive and finite, a size below 1, or occupied.size() != voxel_count().
  void validate() const;
};

}  // namespace autotrans::planner
