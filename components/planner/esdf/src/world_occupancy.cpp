#include "autotrans/planner/world_occupancy.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <variant>

namespace autotrans::planner {

using Eigen::Vector3d;
using Eigen::Vector3i;
using Cube = WorldOccupancy::Cube;
using RoundSolid = WorldOccupancy::RoundSolid;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Voxel indices first..last along one axis; empty when first > last.
struct IndexRange {
  int first;
  int last;
  bool empty() const { return first > last; }
};

// One axis of a grid: voxel i has its centre at origin + (i + 1/2) * edge.
struct Axis {
  double origin;
  double inverse_edge;
  int count;

  // Continuous index u of coordinate x: centres sit at integer u.
  double centre_index(double x) const { return (x - origin) * inverse_edge - 0.5; }

  // Voxels whose centres lie in the closed interval [lo, hi]. With keep_thin, an
  // interval that covers no centre at all yields the voxel containing its middle.
  IndexRange centres_within(double lo, double hi, bool keep_thin = false) const {
    double first = std::ceil(centre_index(lo));
    double last = std::floor(centre_index(hi));
    if (keep_thin && first > last && lo <= hi) first = last = std::floor(centre_index(0.5 * (lo + hi)) + 0.5);
    // Clamp in double first so that far intervals cannot overflow int.
    return {static_cast<int>(std::clamp(first, 0.0, static_cast<double>(count))),
            static_cast<int>(std::clamp(last, -1.0, count - 1.0))};
  }
  // The voxel containing x, if any.
  int voxel_of(double x) const {
    const double i = std::floor((x - origin) * inverse_edge);
    return i >= 0.0 && i < count ? static_cast<int>(i) : -1;
  }
};

struct GridAxes {
  Axis x, y, z;
  explicit GridAxes(const OccupancyGrid& grid)
      : x{grid.origin.x(), 1.0 / grid.resolution, grid.size.x()},
        y{grid.origin.y(), 1.0 / grid.resolution, grid.size.y()},
        z{grid.origin.z(), 1.0 / grid.resolution, grid.size.z()} {}
  double center_y(int j) const { return y.origin + (j + 0.5) / y.inverse_edge; }
  double center_z(int k) const { return z.origin + (k + 0.5) / z.inverse_edge; }
};

void fill_run(OccupancyGrid& grid, int j, int k, const IndexRange& run, std::uint8_t value) {
  if (run.empty()) return;
  std::uint8_t* row = grid.occupied.data() + grid.index(0, j, k);
  std::fill(row + run.first, row + run.last + 1, value);
}

void fill_block(OccupancyGrid& grid, const IndexRange& rx, const IndexRange& ry, const IndexRange& rz,
                std::uint8_t value) {
  if (rx.empty() || ry.empty()) return;
  for (int k = rz.first; k <= rz.last; ++k) {
    for (int j = ry.first; j <= ry.last; ++j) fill_run(grid, j, k, rx, value);
  }
}

void fill_cube(OccupancyGrid& grid, const GridAxes& axes, const Cube& cube) {
  fill_block(grid, axes.x.centres_within(cube.min.x(), cube.max.x(), true),
             axes.y.centres_within(cube.min.y(), cube.max.y(), true),
             axes.z.centres_within(cube.min.z(), cube.max.z(), true), 1);
}

// Interval of t with |a t + b| <= half: (-inf, inf), empty (lo > hi) or [lo, hi].
void slab_interval(double a, double b, double half, double& lo, double& hi) {
  if (std::abs(a) < 1e-12) {
    lo = std::abs(b) <= half ? -kInfinity : kInfinity;
    hi = -lo;
    return;
  }
  lo = (-half - b) / a;
  hi = (half - b) / a;
  if (lo > hi) std::swap(lo, hi);
}

// Half extents of the solid's axis-aligned bounding box.
Vector3d bounding_half(const RoundSolid& solid) {
  if (solid.shape != RoundSolid::Shape::TurnedBox) return solid.half;
  const double c = std::abs(solid.cos_yaw), s = std::abs(solid.sin_yaw);
  return {c * solid.half.x() + s * solid.half.y(), s * solid.half.x() + c * solid.half.y(), solid.half.z()};
}

// The x interval, relative to the centre, of the solid's section by the line at
// (dy, dz) from the centre (inside the z extent for boxes and cylinders).
void row_interval(const RoundSolid& solid, double dy, double dz, double& lo, double& hi) {
  switch (solid.shape) {
    case RoundSolid::Shape::TurnedBox: {
      // Box axes: x' = c dx + s dy, y' = -s dx + c dy; |x'| <= hx and |y'| <= hy.
      double lo_y, hi_y;
      slab_interval(solid.cos_yaw, solid.sin_yaw * dy, solid.half.x(), lo, hi);
      slab_interval(-solid.sin_yaw, solid.cos_yaw * dy, solid.half.y(), lo_y, hi_y);
      lo = std::max(lo, lo_y);
      hi = std::min(hi, hi_y);
      return;
    }
    case RoundSolid::Shape::Cylinder:
    case RoundSolid::Shape::Sphere: {
      // dx^2 + dy^2 (+ dz^2 for the sphere) <= r^2.
      const double lift = solid.shape == RoundSolid::Shape::Sphere ? dz * dz : 0.0;
      const double remaining = solid.half.x() * solid.half.x() - dy * dy - lift;
      hi = remaining >= 0.0 ? std::sqrt(remaining) : -kInfinity;
      lo = -hi;
      return;
    }
  }
}

void fill_round_solid(OccupancyGrid& grid, const GridAxes& axes, const RoundSolid& solid) {
  const Vector3d extent = bounding_half(solid);
  const IndexRange ry = axes.y.centres_within(solid.center.y() - extent.y(), solid.center.y() + extent.y());
  const IndexRange rz = axes.z.centres_within(solid.center.z() - extent.z(), solid.center.z() + extent.z());
  for (int k = rz.first; k <= rz.last; ++k) {
    const double dz = axes.center_z(k) - solid.center.z();
    for (int j = ry.first; j <= ry.last; ++j) {
      double lo = 0.0, hi = -1.0;
      row_interval(solid, axes.center_y(j) - solid.center.y(), dz, lo, hi);
      if (lo <= hi) fill_run(grid, j, k, axes.x.centres_within(solid.center.x() + lo, solid.center.x() + hi), 1);
    }
  }
  const int i = axes.x.voxel_of(solid.center.x()), j = axes.y.voxel_of(solid.center.y()),
            k = axes.z.voxel_of(solid.center.z());
  if (i >= 0 && j >= 0 && k >= 0) grid.occupied[grid.index(i, j, k)] = 1;
}

template <class Tree>
void append_occupied_leaves(const Tree& tree, const Vector3d& offset, std::vector<Cube>& leaves) {
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Vector3d center = Vector3d(it.getX(), it.getY(), it.getZ()) + offset;
    const double half = 0.5 * it.getSize();
    leaves.push_back({center.array() - half, center.array() + half});
  }
}

// Appends the occupied leaves of one octomap obstacle; returns the tree's resolution.
double read_octomap_leaves(const scenario::OctomapFile& octomap, std::size_t obstacle,
                           std::vector<Cube>& leaves) {
  const std::string key = "obstacles[" + std::to_string(obstacle) + "].octomap.file";
  if (std::filesystem::path(octomap.file).extension() == ".bt") {
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(octomap.file)) throw scenario::ScenarioError(octomap.file, 0, key, "cannot read a .bt OcTree");
    append_occupied_leaves(tree, octomap.offset, leaves);
    return tree.getResolution();
  }
  const std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(octomap.file));
  if (const auto* plain = dynamic_cast<const octomap::OcTree*>(tree.get())) {
    append_occupied_leaves(*plain, octomap.offset, leaves);
  } else if (const auto* color = dynamic_cast<const octomap::ColorOcTree*>(tree.get())) {
    append_occupied_leaves(*color, octomap.offset, leaves);
  } else if (const auto* stamped = dynamic_cast<const octomap::OcTreeStamped*>(tree.get())) {
    append_occupied_leaves(*stamped, octomap.offset, leaves);
  } else {
    throw scenario::ScenarioError(octomap.file, 0, key, "not an OcTree, ColorOcTree or OcTreeStamped (.ot)");
  }
  return tree->getResolution();
}

}  // namespace

WorldOccupancy::WorldOccupancy(const scenario::World& world) : bounds_(world.scenario().bounds) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  double leaf_resolution = kInfinity;
  std::vector<Cube> leaves;
  const auto& obstacles = world.scenario().obstacles;
  for (std::size_t n = 0; n < obstacles.size(); ++n) {
    const scenario::Obstacle& obstacle = obstacles[n];
    if (const auto* box = std::get_if<scenario::AxisAlignedBox>(&obstacle)) {
      boxes_.push_back({box->min, box->max});
    } else if (const auto* turned = std::get_if<scenario::TurnedBox>(&obstacle)) {
      const double yaw = turned->yaw_deg * kDegree;
      round_solids_.push_back({RoundSolid::Shape::TurnedBox, turned->center, 0.5 * turned->size,
                               std::cos(yaw), std::sin(yaw)});
    } else if (const auto* cylinder = std::get_if<scenario::Cylinder>(&obstacle)) {
      round_solids_.push_back(
          {RoundSolid::Shape::Cylinder,
           Vector3d(cylinder->center.x(), cylinder->center.y(), 0.5 * (cylinder->z_min + cylinder->z_max)),
           Vector3d(cylinder->radius, cylinder->radius, 0.5 * (cylinder->z_max - cylinder->z_min))});
    } else if (const auto* sphere = std::get_if<scenario::Sphere>(&obstacle)) {
      round_solids_.push_back({RoundSolid::Shape::Sphere, sphere->center, Vector3d::Constant(sphere->radius)});
    } else if (const auto* octomap = std::get_if<scenario::OctomapFile>(&obstacle)) {
      leaf_resolution = std::min(leaf_resolution, read_octomap_leaves(*octomap, n, leaves));
    }
  }
  if (leaves.empty()) return;

  // Counting sort of the leaves into buckets (cubes of 16 finest leaves) by centre.
  bucket_edge_ = 16.0 * leaf_resolution;
  Vector3d lowest = Vector3d::Constant(kInfinity), highest = -lowest;
  for (const Cube& leaf : leaves) {
    const Vector3d center = 0.5 * (leaf.min + leaf.max);
    lowest = lowest.cwiseMin(center);
    highest = highest.cwiseMax(center);
    largest_leaf_half_ = std::max(largest_leaf_half_, 0.5 * (leaf.max.x() - leaf.min.x()));
  }
  bucket_origin_ = lowest;
  bucket_count_ = ((highest - lowest) / bucket_edge_).array().floor().cast<int>() + 1;
  const auto bucket_of = [&](const Cube& leaf) {
    const Vector3i b = ((0.5 * (leaf.min + leaf.max) - bucket_origin_) / bucket_edge_)
                           .array().floor().cast<int>().min(bucket_count_.array() - 1).max(0);
    return static_cast<std::size_t>(b.x()) +
           static_cast<std::size_t>(bucket_count_.x()) *
               (static_cast<std::size_t>(b.y()) + static_cast<std::size_t>(bucket_count_.y()) * b.z());
  };
  const std::size_t buckets = static_cast<std::size_t>(bucket_count_.prod());
  bucket_start_.assign(buckets + 1, 0);
  for (const Cube& leaf : leaves) ++bucket_start_[bucket_of(leaf) + 1];
  for (std::size_t b = 0; b < buckets; ++b) bucket_start_[b + 1] += bucket_start_[b];
  std::vector<std::uint32_t> cursor(bucket_start_.begin(), bucket_start_.end() - 1);
  leaves_.resize(leaves.size());
  for (const Cube& leaf : leaves) leaves_[cursor[bucket_of(leaf)]++] = leaf;
}

void WorldOccupancy::rasterize(OccupancyGrid& grid) const {
  grid.occupied.resize(grid.voxel_count());
  const GridAxes axes(grid);
  // Outside the bounds is solid: fill everything, then clear the centres inside.
  std::fill(grid.occupied.begin(), grid.occupied.end(), std::uint8_t{1});
  const IndexRange inside_z = axes.z.centres_within(bounds_.min.z(), bounds_.max.z());
  fill_block(grid, axes.x.centres_within(bounds_.min.x(), bounds_.max.x()),
             axes.y.centres_within(bounds_.min.y(), bounds_.max.y()), inside_z, 0);
  for (const Cube& box : boxes_) fill_cube(grid, axes, box);
  for (const RoundSolid& solid : round_solids_) fill_round_solid(grid, axes, solid);
  rasterize_leaves(grid);
}

void WorldOccupancy::rasterize_leaves(OccupancyGrid& grid) const {
  if (leaves_.empty()) return;
  const GridAxes axes(grid);
  // Buckets whose leaves can reach the grid: leaf centres within the grid's box grown
  // by the largest leaf half edge (and half a voxel for the thin-leaf rule).
  const double reach = largest_leaf_half_ + grid.resolution;
  const Vector3d grid_lo = grid.origin.array() - reach;
  const Vector3d grid_hi = (grid.origin + grid.size.cast<double>() * grid.resolution).array() + reach;
  const Vector3d first = ((grid_lo - bucket_origin_) / bucket_edge_).array().floor();
  const Vector3d last = ((grid_hi - bucket_origin_) / bucket_edge_).array().floor();
  if ((last.array() < 0.0).any() || (first.array() >= bucket_count_.cast<double>().array()).any()) return;
  const Vector3i lo = first.cwiseMax(0.0).cast<int>();
  const Vector3i hi = last.cast<int>().cwiseMin(bucket_count_ - Vector3i::Ones());
  for (int bz = lo.z(); bz <= hi.z(); ++bz) {
    for (int by = lo.y(); by <= hi.y(); ++by) {
      const std::size_t row = static_cast<std::size_t>(bucket_count_.x()) *
                              (static_cast<std::size_t>(by) + static_cast<std::size_t>(bucket_count_.y()) * bz);
      const std::uint32_t begin = bucket_start_[row + lo.x()], end = bucket_start_[row + hi.x() + 1];
      for (std::uint32_t n = begin; n < end; ++n) fill_cube(grid, axes, leaves_[n]);
    }
  }
}

}  // namespace autotrans::planner
