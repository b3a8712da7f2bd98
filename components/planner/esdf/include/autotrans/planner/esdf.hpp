// Signed Euclidean distance field (ESDF) on a voxel grid, queried with trilinear
// interpolation of value and gradient: the planner keeps every whole-body bubble clear
// of obstacles through it. World frame (x forward, y left, z up), metres.
//
// Values at voxel centres. The grid's voxels are occupied or free (see
// WorldOccupancy for how solids are rasterised). With h the resolution, D_occ(c) the
// Euclidean distance from centre c to the nearest occupied centre and D_free(c) that
// to the nearest free centre (both exact: Felzenszwalb & Huttenlocher's squared
// distance transform, run once for each set), the stored value is
//   free c:      v(c) =   D_occ(c)  - h/2   (>= +h/2)
//   occupied c:  v(c) = -(D_free(c) - h/2)  (<= -h/2)
// clamped to [-max_distance, max_distance]. The half-voxel shift puts the zero level
// halfway between neighbouring free and occupied centres, where the voxel faces are,
// and keeps |gradient| near 1 across it. A grid with no occupied (free) voxel holds
// +max_distance (-max_distance) everywhere.
//
// Error bound against the exact signed distance sd (distance to the union of solids
// outside, minus the depth into that union inside). Occupied centres lie in the
// solids and free centres outside, so D_occ >= sd on free centres and D_free >= -sd
// on occupied ones: always v(c) >= sd(c) - h/2 at a free centre, v(c) <= sd(c) + h/2
// at an occupied one. The other side needs the geometry to be resolved: if every point
// of the solids lies within h*sqrt(3) of an occupied centre and every free point within
// h*sqrt(3) of a free centre (true when solids and gaps are at least h*sqrt(3) thick,
// e.g. boxes with edges >= h*sqrt(3), radii >= h*sqrt(3)/2), then at every centre
//   -(sqrt(3) - 1/2) h <= v(c) - sd(c) <= (sqrt(3) - 1/2) h     (~ 1.23 h),
// reached at a box corner that no centre hits. Trilinear interpolation of a
// 1-Lipschitz function adds at most sum_k w_k |c_k - p| <= h*sqrt(3)/2 (cell middle), so
// at any point of the grid
//   |distance(p) - sd(p)| <= (3*sqrt(3) - 1)/2 * h   (~ 2.10 h; 0.21 m at h = 0.1 m).
// Measured max errors are 0.06-0.09 m at h = 0.1 m for analytic scenes and 0.14 m
// on the geb079 laser map (tests print them). Thinner solids may be widened by up to
// h/2 (WorldOccupancy's rules) or, for turned boxes, cylinders and spheres thinner
// than a voxel, show gaps. Two differences from World::signed_distance are not
// errors: inside overlapping solids (a cylinder standing on the floor, a wall of
// leaves) World reports minus the depth into the single deepest solid, this field the
// depth into their union; and a local grid cannot see solids beyond its faces, so
// within max_distance of a face (not backed by the bounds) values can exceed the true
// distance -- build the region with a margin of the largest clearance that matters.
//
// Points outside the grid: with q the nearest point of the box spanned by the voxel
// centres, distance(p) = distance(q) - |p - q| (a lower bound for any 1-Lipschitz
// extension: conservative, and continuous), gradient = the in-box components of
// grad distance(q) minus (p - q)/|p - q|.
//
// Queries are const, allocate nothing and may run concurrently. rebuild() replaces the
// field in place, reusing its storage (a same-sized or smaller region allocates nothing).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "autotrans/planner/distance_transform.hpp"
#include "autotrans/planner/occupancy_grid.hpp"
#include "autotrans/planner/world_occupancy.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner {

struct EsdfParams {
  double resolution = 0.1;   // voxel edge, m, > 0 (ignored by the OccupancyGrid constructor)
  double max_distance = 3.0;  // |values| are clamped to this, m, > 0
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class Esdf {
 public:
  // Lipschitz bound of distance(p) over all of space, 1 + sqrt(3). Neighbouring centres'
  // values differ by at most h (both free or both occupied: a distance to a set is
  // 1-Lipschitz; free next to occupied: +h/2 and -h/2; clamping keeps it), so in a cell
  // each partial derivative of the trilinear interpolant, a convex combination of edge
  // differences over h, is at most 1 and |gradient| <= sqrt(3). Outside the box of
  // centres, v(q(p)) - |p - q(p)| adds at most 1 (q is 1-Lipschitz, so is |p - q(p)|).
  static constexpr double kLipschitzBound = 2.7320508075688772;

  // Builds over the axis-aligned region [lo, hi] of `world`, clipped to the scenario
  // bounds grown by one voxel and grown to them where [lo, hi] reaches a face of the
  // bounds, so the bounds' solid shows (the outermost centres lie outside). The voxel lattice is
  // global: voxel corners at integer multiples of params.resolution, so successive
  // local grids agree; the grid's centres cover the clipped region. Reads the
  // scenario's octomap files again: for repeated rebuilds keep a WorldOccupancy and
  // use the next constructor. Throws std::invalid_argument for an invalid parameter or
  // a region that misses the bounds or is not finite.
  Esdf(const scenario::World& world, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
       const EsdfParams& params);
  Esdf(const WorldOccupancy& solids, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
       const EsdfParams& params);

  // From a plain occupancy grid (e.g. an OctoMap map from the mapper); the grid's own
  // origin and resolution are used, params.resolution is ignored. Needs at least 2
  // voxels along every axis. Throws std::invalid_argument.
  Esdf(const OccupancyGrid& grid, const EsdfParams& params);

  // The field the matching constructor would build, built into this object's storage:
  // the values, the rasterised region and the transform's scratch are reused, so a
  // rebuild no larger than an earlier one allocates nothing and touches no fresh pages
  // (that cost is a large part of a fresh build: docs/benchmarks.md, "ESDF"). The same
  // exceptions as the constructors, thrown before anything changes: on bad input the
  // field stays as it was.
  void rebuild(const WorldOccupancy& solids, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               const EsdfParams& params);
  void rebuild(const OccupancyGrid& grid, const EsdfParams& params);

  // Signed distance, m: > 0 free, < 0 inside a solid; trilinear interpolation of the
  // voxel-centre values (see above).
  double distance(const Eigen::Vector3d& p) const;
  // The same value, and the gradient (dimensionless) of that same interpolant.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

  // Lowest corner of voxel (0, 0, 0), m.
  const Eigen::Vector3d& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  Eigen::Vector3i size() const { return size_; }

  // The stored value at voxel (i, j, k), m; negative exactly for occupied voxels.
  double voxel_value(int i, int j, int k) const { return values_[index(i, j, k)]; }
  bool occupied(int i, int j, int k) const { return values_[index(i, j, k)] < 0.0f; }
  Eigen::Vector3d voxel_center(int i, int j, int k) const {
    return origin_ + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * resolution_;
  }

 private:
  void build(const OccupancyGrid& grid, double max_distance);
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + stride_y_ * static_cast<std::size_t>(j) +
           stride_z_ * static_cast<std::size_t>(k);
  }
  // Value and gradient of the trilinear interpolant at q, which must lie in the box of
  // the voxel centres.
  double interpolate(const Eigen::Vector3d& q, Eigen::Vector3d* gradient) const;

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.1;
  double inv_resolution_ = 10.0;
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  std::size_t stride_y_ = 0;
  std::size_t stride_z_ = 0;
  Eigen::Vector3d first_center_ = Eigen::Vector3d::Zero();  // centre of voxel (0, 0, 0)
  Eigen::Vector3d last_center_ = Eigen::Vector3d::Zero();   // centre of the last voxel
  std::vector<float> values_;  // m, x fastest

  // Storage kept for rebuild(), not part of the field.
  OccupancyGrid region_;                  // the last region rasterised from a WorldOccupancy
  std::vector<float> to_free_;            // squared voxel distances to the nearest free centre
  DistanceTransformScratch transform_scratch_;
};

}  // namespace autotrans::planner
