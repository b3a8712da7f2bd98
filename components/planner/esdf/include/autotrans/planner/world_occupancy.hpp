// The solids of a scenario::World prepared for rasterisation into occupancy grids, so
// that a local ESDF can be rebuilt for every replan. World frame, metres.
//
// Rasterisation rule: a voxel is occupied when its centre lies in a solid (closed
// sets: boxes, turned boxes, vertical cylinders, spheres, OctoMap leaf cubes) or
// outside the scenario bounds. Two additions keep small solids from vanishing between
// voxel centres:
//  - an axis-aligned box or OctoMap leaf whose extent along an axis covers no voxel
//    centre occupies, along that axis, the voxel containing the middle of its extent
//    (so a 0.08 m leaf wall stays watertight on a 0.1 m grid);
//  - every turned box, cylinder and sphere occupies the voxel containing its centre.
// Each solid touches only the voxels of its bounding box and fills runs of voxels per
// row from a closed-form interval (no per-voxel inside tests).
//
// scenario::World does not expose its OctoMap leaves, so the constructor reads the
// octomap files of the scenario again (same rules: .bt OcTree, .ot OcTree /
// ColorOcTree / OcTreeStamped; occupied leaves; offset applied) and buckets the leaves
// in cubes of 16 leaf edges for region queries. Build it once per World; rasterize() is
// const and may run concurrently on different grids.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "autotrans/planner/occupancy_grid.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner {

class WorldOccupancy {
 public:
  // Throws scenario::ScenarioError when an octomap file cannot be read.
  explicit WorldOccupancy(const scenario::World& world);

  // Marks the solids in `grid` (origin, resolution and size set by the caller; the
  // flags are overwritten). Allocates nothing when grid.occupied has the right size.
  void rasterize(OccupancyGrid& grid) const;

  const scenario::Bounds& bounds() const { return bounds_; }
  std::size_t leaf_count() const { return leaves_.size(); }

  // An axis-aligned cube (box obstacle or OctoMap leaf), world frame, m.
  struct Cube {
    Eigen::Vector3d min;
    Eigen::Vector3d max;
  };
  // A turned box, vertical cylinder or sphere: centre and the data of its shape.
  struct RoundSolid {
    enum class Shape : std::uint8_t { TurnedBox, Cylinder, Sphere };
    Shape shape;
    Eigen::Vector3d center;  // cylinder: axis point at mid-height
    Eigen::Vector3d half;    // turned box: half edges in its axes; cylinder (r, r, half height); sphere (r, r, r)
    double cos_yaw = 1.0;    // turned box: yaw about +z
    double sin_yaw = 0.0;
  };

 private:
  void rasterize_leaves(OccupancyGrid& grid) const;

  scenario::Bounds bounds_;
  std::vector<Cube> boxes_;
  std::vector<RoundSolid> round_solids_;
  // Leaves sorted by bucket; bucket b holds leaves_[bucket_start_[b] .. bucket_start_[b + 1]).
  std::vector<Cube> leaves_;
  std::vector<std::uint32_t> bucket_start_;
  Eigen::Vector3d bucket_origin_ = Eigen::Vector3d::Zero();
  double bucket_edge_ = 1.0;
  Eigen::Vector3i bucket_count_ = Eigen::Vector3i::Zero();
  double largest_leaf_half_ = 0.0;
};

}  // namespace autotrans::planner
