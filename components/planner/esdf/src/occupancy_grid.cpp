#include "autotrans/planner/occupancy_grid.hpp"

#include <cmath>
#include <stdexcept>

namespace autotrans::planner {

void OccupancyGrid::reset(const Eigen::Vector3d& new_origin, double new_resolution,
                          const Eigen::Vector3i& new_size) {
  origin = new_origin;
  resolution = new_resolution;
  size = new_size;
  occupied.assign(voxel_count(), 0);
}

void OccupancyGrid::validate() const {
  if (!origin.allFinite()) throw std::invalid_argument("OccupancyGrid.origin: not finite");
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("OccupancyGrid.resolution: must be positive and finite");
  }
  if (size.minCoeff() < 1) throw std::invalid_argument("OccupancyGrid.size: every entry must be >= 1");
  if (occupied.size() != voxel_count()) {
    throw std::invalid_argument("OccupancyGrid.occupied: has " + std::to_string(occupied.size()) +
                                " flags, size needs " + std::to_string(voxel_count()));
  }
}

}  // namespace autotrans::planner
