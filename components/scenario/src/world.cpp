#include "autotrans/scenario/world.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "bvh.hpp"
#include "geometry.hpp"
#include "voxel_grid.hpp"

namespace autotrans::scenario {

using Eigen::Vector3d;
using geometry::kInfinity;

namespace {

// An analytic obstacle in world frame.
struct Solid {
  enum class Shape : std::uint8_t { Box, TurnedBox, Cylinder, Sphere };
  Shape shape;
  std::uint32_t obstacle;  // index in Scenario::obstacles
  Vector3d center;         // cylinder: axis point at mid-height
  Vector3d half;           // boxes: half edge lengths; cylinder: (r, r, half height); sphere: (r, r, r)
  double cos_yaw = 1.0;    // turned box: rotation about +z from world to box axes
  double sin_yaw = 0.0;

  // World vector -> the solid's axes (R_z(yaw)^T v).
  Vector3d to_local(const Vector3d& v) const {
    return {cos_yaw * v.x() + sin_yaw * v.y(), -sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
  }
  Vector3d to_world(const Vector3d& v) const {
    return {cos_yaw * v.x() - sin_yaw * v.y(), sin_yaw * v.x() + cos_yaw * v.y(), v.z()};
  }
  Aabb box() const {
    Vector3d extent = half;
    if (shape == Shape::TurnedBox) {
      const double c = std::abs(cos_yaw), s = std::abs(sin_yaw);
      extent = {c * half.x() + s * half.y(), s * half.x() + c * half.y(), half.z()};
    }
    return {center - extent, center + extent};
  }
};

// An occupied OctoMap leaf: the cube center +- half (world frame, offset applied).
struct Leaf {
  Vector3d center;
  double half;
  std::uint32_t obstacle;
};

double solid_signed_distance(const Solid& s, const Vector3d& p) {
  switch (s.shape) {
    case Solid::Shape::Box:
      return geometry::box_signed_distance(p - s.center, s.half);
    case Solid::Shape::TurnedBox:
      return geometry::box_signed_distance(s.to_local(p - s.center), s.half);
    case Solid::Shape::Cylinder:
      return geometry::cylinder_signed_distance(p - s.center, s.half.x(), s.half.z());
    case Solid::Shape::Sphere:
      return geometry::sphere_signed_distance(p - s.center, s.half.x());
  }
  return kInfinity;
}

Vector3d solid_closest_point(const Solid& s, const Vector3d& p) {
  switch (s.shape) {
    case Solid::Shape::Box:
      return s.center + geometry::box_closest_point(p - s.center, s.half);
    case Solid::Shape::TurnedBox:
      return s.center + s.to_world(geometry::box_closest_point(s.to_local(p - s.center), s.half));
    case Solid::Shape::Cylinder:
      return s.center + geometry::cylinder_closest_point(p - s.center, s.half.x(), s.half.z());
    case Solid::Shape::Sphere:
      return s.center + geometry::sphere_closest_point(p - s.center, s.half.x());
  }
  return p;
}

geometry::SegmentMinimum solid_segment_minimum(const Solid& s, const Vector3d& a, const Vector3d& b) {
  switch (s.shape) {
    case Solid::Shape::Box:
      return geometry::box_segment_minimum(a - s.center, b - s.center, s.half);
    case Solid::Shape::TurnedBox:
      return geometry::box_segment_minimum(s.to_local(a - s.center), s.to_local(b - s.center), s.half);
    case Solid::Shape::Cylinder:
      return geometry::cylinder_segment_minimum(a - s.center, b - s.center, s.half.x(), s.half.z());
    case Solid::Shape::Sphere:
      return geometry::sphere_segment_minimum(a - s.center, b - s.center, s.half.x());
  }
  return {kInfinity, 0.0};
}

bool solid_ray_interval(const Solid& s, const Vector3d& o, const Vector3d& d, double& t_in,
                        double& t_out) {
  switch (s.shape) {
    case Solid::Shape::Box:
      return geometry::box_ray_interval(o - s.center, d, s.half, t_in, t_out);
    case Solid::Shape::TurnedBox:
      return geometry::box_ray_interval(s.to_local(o - s.center), s.to_local(d), s.half, t_in, t_out);
    case Solid::Shape::Cylinder:
      return geometry::cylinder_ray_interval(o - s.center, d, s.half.x(), s.half.z(), t_in, t_out);
    case Solid::Shape::Sphere:
      return geometry::sphere_ray_interval(o - s.center, d, s.half.x(), t_in, t_out);
  }
  return false;
}

template <class Tree>
void add_occupied_leaves(const Tree& tree, std::uint32_t obstacle, const Vector3d& offset,
                         std::vector<Leaf>& leaves) {
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    leaves.push_back({Vector3d(it.getX(), it.getY(), it.getZ()) + offset, 0.5 * it.getSize(), obstacle});
  }
}

// Appends the occupied leaves; returns the tree's resolution (m).
double load_octomap(const OctomapFile& octomap, std::uint32_t obstacle, std::vector<Leaf>& leaves) {
  const std::string key = "obstacles[" + std::to_string(obstacle) + "].octomap.file";
  const std::string extension = std::filesystem::path(octomap.file).extension().string();
  if (extension == ".bt") {
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(octomap.file)) {
      throw ScenarioError(octomap.file, 0, key, "cannot read a binary OcTree (.bt)");
    }
    add_occupied_leaves(tree, obstacle, octomap.offset, leaves);
    return tree.getResolution();
  }
  std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(octomap.file));
  if (!tree) throw ScenarioError(octomap.file, 0, key, "cannot read an OcTree (.ot)");
  if (const auto* plain = dynamic_cast<const octomap::OcTree*>(tree.get())) {
    add_occupied_leaves(*plain, obstacle, octomap.offset, leaves);
  } else if (const auto* color = dynamic_cast<const octomap::ColorOcTree*>(tree.get())) {
    add_occupied_leaves(*color, obstacle, octomap.offset, leaves);
  } else if (const auto* stamped = dynamic_cast<const octomap::OcTreeStamped*>(tree.get())) {
    add_occupied_leaves(*stamped, obstacle, octomap.offset, leaves);
  } else {
    throw ScenarioError(octomap.file, 0, key,
                        "unsupported tree type '" + tree->getTreeType() +
                            "' (expected OcTree, ColorOcTree or OcTreeStamped)");
  }
  return tree->getResolution();
}

// Which solid a query ended on.
struct Nearest {
  enum class Source { Bounds, Solid, Leaf };
  double value;
  Source source = Source::Bounds;
  std::uint32_t index = 0;
  double t = 0.0;  // segment parameter of the minimum
};

// Euclidean gap between two boxes (0 when they overlap).
double box_gap(const Vector3d& lo1, const Vector3d& hi1, const Vector3d& lo2, const Vector3d& hi2) {
  return (lo1 - hi2).cwiseMax(lo2 - hi1).cwiseMax(0.0).norm();
}

}  // namespace

struct World::Impl {
  Scenario scenario;
  Vector3d bounds_center, bounds_half;
  std::vector<Solid> solids;
  Bvh solid_tree;
  std::vector<Leaf> leaves;
  Bvh leaf_tree;
  std::vector<VoxelGrid> grids;  // one per octomap obstacle with leaves, for rays

  // Outside the bounds is solid: sd = -sd_box(bounds).
  double bounds_signed_distance(const Vector3d& p) const {
    return -geometry::box_signed_distance(p - bounds_center, bounds_half);
  }

  Nearest nearest_to_point(const Vector3d& p) const {
    Nearest nearest{bounds_signed_distance(p)};
    double best = nearest.value;
    const auto node_bound = [&](const Bvh::Node& node) {
      return geometry::corner_box_signed_distance(p, node.lo, node.hi);
    };
    solid_tree.best_first(best, node_bound, [&](std::uint32_t i, double& current) {
      const double value = solid_signed_distance(solids[i], p);
      if (value < current) {
        current = value;
        nearest = {value, Nearest::Source::Solid, i};
      }
    });
    leaf_tree.best_first(best, node_bound, [&](std::uint32_t i, double& current) {
      const Leaf& leaf = leaves[i];
      const double value =
          geometry::box_signed_distance(p - leaf.center, Vector3d::Constant(leaf.half));
      if (value < current) {
        current = value;
        nearest = {value, Nearest::Source::Leaf, i};
      }
    });
    return nearest;
  }

  Nearest nearest_to_segment(const Vector3d& a, const Vector3d& b) const {
    const double sd_a = bounds_signed_distance(a), sd_b = bounds_signed_distance(b);
    // sd of the bounds' outside is concave along a segment: its minimum is at an end.
    Nearest nearest = sd_a <= sd_b ? Nearest{sd_a, Nearest::Source::Bounds, 0, 0.0}
                                   : Nearest{sd_b, Nearest::Source::Bounds, 0, 1.0};
    double best = nearest.value;
    const Vector3d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const Vector3d mid = 0.5 * (a + b);
    const double half_length = 0.5 * (b - a).norm();
    // Lower bound of g over a node box: the gap between the boxes when positive,
    // else sd at the midpoint less half the length (sd is 1-Lipschitz).
    const auto node_bound = [&](const Bvh::Node& node) {
      const double gap = box_gap(lo, hi, node.lo, node.hi);
      const double near_mid = geometry::corner_box_signed_distance(mid, node.lo, node.hi) - half_length;
      return gap > 0.0 ? std::max(gap, near_mid) : near_mid;
    };
    solid_tree.best_first(best, node_bound, [&](std::uint32_t i, double& current) {
      const Solid& solid = solids[i];
      const Aabb box = solid.box();
      const double gap = box_gap(lo, hi, box.lo, box.hi);
      if (gap > 0.0 && gap >= current) return;
      const auto minimum = solid_segment_minimum(solid, a, b);
      if (minimum.clearance < current) {
        current = minimum.clearance;
        nearest = {minimum.clearance, Nearest::Source::Solid, i, minimum.t};
      }
    });
    leaf_tree.best_first(best, node_bound, [&](std::uint32_t i, double& current) {
      const Leaf& leaf = leaves[i];
      const Vector3d half = Vector3d::Constant(leaf.half);
      const double gap = box_gap(lo, hi, leaf.center - half, leaf.center + half);
      if (gap > 0.0 && gap >= current) return;
      const auto minimum = geometry::box_segment_minimum(a - leaf.center, b - leaf.center, half);
      if (minimum.clearance < current) {
        current = minimum.clearance;
        nearest = {minimum.clearance, Nearest::Source::Leaf, i, minimum.t};
      }
    });
    return nearest;
  }

  std::optional<double> raycast(const Vector3d& o, const Vector3d& d, double max_range) const {
    if (!(max_range >= 0.0)) return std::nullopt;
    if (bounds_signed_distance(o) <= 0.0) return 0.0;
    // From inside the bounds the ray leaves them through the nearest exit face.
    const double exit = bounds_exit(o, d);
    bool hit = exit <= max_range;
    double best = std::min(exit, max_range);
    // Slab test per node: t = (plane - o) / d = plane * inv - o * inv, one fused
    // multiply-add per plane. An axis the ray is parallel to (d_i = 0) is tested
    // directly: there inv is infinite and plane * inv - o * inv would be inf - inf
    // (NaN), which culled nodes the ray passes through.
    const Vector3d inv = d.cwiseInverse();
    const Vector3d o_inv = o.cwiseProduct(inv);
    const auto node_bound = [&](const Bvh::Node& node) {
      double t_in = 0.0, t_out = kInfinity;
      for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0) {
          if (o[i] < node.lo[i] || o[i] > node.hi[i]) return kInfinity;
          continue;
        }
        const double t1 = node.lo[i] * inv[i] - o_inv[i], t2 = node.hi[i] * inv[i] - o_inv[i];
        t_in = std::max(t_in, std::min(t1, t2));
        t_out = std::min(t_out, std::max(t1, t2));
      }
      return t_in <= t_out ? t_in : kInfinity;
    };
    solid_tree.best_first(best, node_bound, [&](std::uint32_t i, double& current) {
      hit |= nearer_hit(solids[i], o, d, current);
    });
    hit |= nearer_voxel_hit(o, d, best);
    if (!hit) return std::nullopt;
    return best;
  }

  // The rays of an image, tile by tile: for each tile of kTile x kTile rays the
  // solids that can meet any ray of it are those whose bounding sphere meets the
  // tile's bounding cone (axis c, half-angle alpha: the widest angle between c and a
  // ray of the tile) within max_range. Each ray then tests only those candidates,
  // nearest bounding sphere first, and stops once the next one starts beyond its best
  // hit. Same answers as raycast() ray by ray (the exact interval tests are shared).
  void raycast_image(const Vector3d& o, const std::vector<Vector3d>& directions, int width, double max_range,
                     std::vector<double>& depth) const {
    constexpr int kTile = 8;
    depth.assign(directions.size(), -1.0);
    if (!(max_range >= 0.0) || width <= 0) return;
    if (bounds_signed_distance(o) <= 0.0) {
      std::fill(depth.begin(), depth.end(), 0.0);
      return;
    }
    const int height = static_cast<int>(directions.size()) / width;
    struct Candidate {
      std::uint32_t solid;
      double near;  // distance from o to the solid's bounding sphere (0 if inside it)
    };
    std::vector<Candidate> candidates;
    candidates.reserve(solids.size());
    for (int row0 = 0; row0 < height; row0 += kTile) {
      for (int col0 = 0; col0 < width; col0 += kTile) {
        const int row1 = std::min(row0 + kTile, height), col1 = std::min(col0 + kTile, width);
        Vector3d axis = Vector3d::Zero();
        for (int r = row0; r < row1; ++r)
          for (int c = col0; c < col1; ++c) axis += directions[static_cast<std::size_t>(r * width + c)];
        axis.normalize();
        double cos_alpha = 1.0;
        for (int r = row0; r < row1; ++r)
          for (int c = col0; c < col1; ++c)
            cos_alpha = std::min(cos_alpha, axis.dot(directions[static_cast<std::size_t>(r * width + c)]));
        const double alpha = std::acos(std::clamp(cos_alpha, -1.0, 1.0));
        candidates.clear();
        for (std::uint32_t i = 0; i < solids.size(); ++i) {
          const Aabb box = solids[i].box();
          const Vector3d centre = 0.5 * (box.lo + box.hi) - o;
          const double radius = 0.5 * (box.hi - box.lo).norm(), distance = centre.norm();
          if (distance - radius > max_range) continue;
          if (distance > radius) {
            // Angle from the axis to the centre, less the sphere's angular radius.
            const double angle = std::acos(std::clamp(axis.dot(centre) / distance, -1.0, 1.0));
            if (angle - std::asin(radius / distance) > alpha) continue;
          }
          candidates.push_back({i, std::max(distance - radius, 0.0)});
        }
        std::sort(candidates.begin(), candidates.end(),
                  [](const Candidate& a, const Candidate& b) { return a.near < b.near; });
        for (int r = row0; r < row1; ++r) {
          for (int c = col0; c < col1; ++c) {
            const std::size_t k = static_cast<std::size_t>(r * width + c);
            const Vector3d& d = directions[k];
            const double exit = bounds_exit(o, d);
            bool hit = exit <= max_range;
            double best = std::min(exit, max_range);
            for (const Candidate& candidate : candidates) {
              if (candidate.near > best) break;
              hit |= nearer_hit(solids[candidate.solid], o, d, best);
            }
            hit |= nearer_voxel_hit(o, d, best);
            if (hit) depth[k] = best;
          }
        }
      }
    }
  }

  // Whether the ray meets `solid` at some t <= best; if so best becomes that t.
  static bool nearer_hit(const Solid& solid, const Vector3d& o, const Vector3d& d, double& best) {
    double t_in = 0.0, t_out = 0.0, t = 0.0;
    if (!(solid_ray_interval(solid, o, d, t_in, t_out) && geometry::first_hit(t_in, t_out, t) && t <= best)) {
      return false;
    }
    best = t;
    return true;
  }

  // The same over the OctoMap leaves (voxel grids with empty-space skipping).
  bool nearer_voxel_hit(const Vector3d& o, const Vector3d& d, double& best) const {
    bool hit = false;
    for (const VoxelGrid& grid : grids) {
      double t = 0.0;
      if (grid.raycast(o, d, best, t) && t <= best) {
        best = t;
        hit = true;
      }
    }
    return hit;
  }

  // Parameter at which o + t d (o inside the bounds) leaves them.
  double bounds_exit(const Vector3d& o, const Vector3d& d) const {
    double exit = kInfinity;
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0.0) exit = std::min(exit, (scenario.bounds.max[i] - o[i]) / d[i]);
      if (d[i] < 0.0) exit = std::min(exit, (scenario.bounds.min[i] - o[i]) / d[i]);
    }
    return exit;
  }

  std::string describe(const Nearest& nearest) const {
    switch (nearest.source) {
      case Nearest::Source::Bounds:
        return "bounds";
      case Nearest::Source::Solid: {
        const std::uint32_t obstacle = solids[nearest.index].obstacle;
        return "obstacle " + std::to_string(obstacle) + " (" +
               kind_name(scenario.obstacles[obstacle]) + ")";
      }
      case Nearest::Source::Leaf: {
        const Leaf& leaf = leaves[nearest.index];
        char text[128];
        std::snprintf(text, sizeof text, "obstacle %u (octomap leaf at (%.3f, %.3f, %.3f))",
                      leaf.obstacle, leaf.center.x(), leaf.center.y(), leaf.center.z());
        return text;
      }
    }
    return "";
  }

  Vector3d closest_point(const Nearest& nearest, const Vector3d& p) const {
    switch (nearest.source) {
      case Nearest::Source::Bounds: {
        if (bounds_signed_distance(p) <= 0.0) return p;
        // Inside the flight volume: the nearest face.
        Vector3d q = p;
        double gap = kInfinity;
        int axis = 0;
        double face = 0.0;
        for (int i = 0; i < 3; ++i) {
          if (p[i] - scenario.bounds.min[i] < gap) {
            gap = p[i] - scenario.bounds.min[i];
            axis = i;
            face = scenario.bounds.min[i];
          }
          if (scenario.bounds.max[i] - p[i] < gap) {
            gap = scenario.bounds.max[i] - p[i];
            axis = i;
            face = scenario.bounds.max[i];
          }
        }
        q[axis] = face;
        return q;
      }
      case Nearest::Source::Solid:
        return solid_closest_point(solids[nearest.index], p);
      case Nearest::Source::Leaf: {
        const Leaf& leaf = leaves[nearest.index];
        return leaf.center + geometry::box_closest_point(p - leaf.center, Vector3d::Constant(leaf.half));
      }
    }
    return p;
  }
};

World::World(Scenario scenario) {
  validate_scenario(scenario);
  auto impl = std::make_shared<Impl>();
  impl->bounds_center = 0.5 * (scenario.bounds.min + scenario.bounds.max);
  impl->bounds_half = 0.5 * (scenario.bounds.max - scenario.bounds.min);
  constexpr double kDegree = std::numbers::pi / 180.0;
  for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
    const auto index = static_cast<std::uint32_t>(k);
    const Obstacle& obstacle = scenario.obstacles[k];
    if (const auto* box = std::get_if<AxisAlignedBox>(&obstacle)) {
      impl->solids.push_back({Solid::Shape::Box, index, 0.5 * (box->min + box->max),
                              0.5 * (box->max - box->min)});
    } else if (const auto* turned = std::get_if<TurnedBox>(&obstacle)) {
      const double yaw = turned->yaw_deg * kDegree;
      impl->solids.push_back({Solid::Shape::TurnedBox, index, turned->center, 0.5 * turned->size,
                              std::cos(yaw), std::sin(yaw)});
    } else if (const auto* cylinder = std::get_if<Cylinder>(&obstacle)) {
      impl->solids.push_back(
          {Solid::Shape::Cylinder, index,
           Vector3d(cylinder->center.x(), cylinder->center.y(), 0.5 * (cylinder->z_min + cylinder->z_max)),
           Vector3d(cylinder->radius, cylinder->radius, 0.5 * (cylinder->z_max - cylinder->z_min))});
    } else if (const auto* sphere = std::get_if<Sphere>(&obstacle)) {
      impl->solids.push_back({Solid::Shape::Sphere, index, sphere->center,
                              Vector3d::Constant(sphere->radius)});
    } else if (const auto* octomap = std::get_if<OctomapFile>(&obstacle)) {
      const std::size_t first = impl->leaves.size();
      const double resolution = load_octomap(*octomap, index, impl->leaves);
      if (impl->leaves.size() > first) {
        std::vector<Aabb> cubes;
        cubes.reserve(impl->leaves.size() - first);
        for (std::size_t i = first; i < impl->leaves.size(); ++i) {
          const Leaf& leaf = impl->leaves[i];
          cubes.push_back({leaf.center.array() - leaf.half, leaf.center.array() + leaf.half});
        }
        impl->grids.emplace_back(cubes, resolution);
      }
    }
  }
  std::vector<Aabb> boxes;
  boxes.reserve(impl->solids.size());
  for (const Solid& solid : impl->solids) boxes.push_back(solid.box());
  impl->solid_tree.build(boxes, 2);
  boxes.clear();
  boxes.reserve(impl->leaves.size());
  for (const Leaf& leaf : impl->leaves) {
    const Vector3d half = Vector3d::Constant(leaf.half);
    boxes.push_back({leaf.center - half, leaf.center + half});
  }
  impl->leaf_tree.build(boxes, 4);
  impl->scenario = std::move(scenario);
  impl_ = std::move(impl);
}

const Scenario& World::scenario() const { return impl_->scenario; }

double World::signed_distance(const Vector3d& p) const { return impl_->nearest_to_point(p).value; }

double World::segment_clearance(const Vector3d& a, const Vector3d& b) const {
  return impl_->nearest_to_segment(a, b).value;
}

std::optional<double> World::raycast(const Vector3d& origin, const Vector3d& unit_direction,
                                     double max_range) const {
  return impl_->raycast(origin, unit_direction, max_range);
}

void World::raycast_image(const Vector3d& origin, const std::vector<Vector3d>& unit_directions, int width,
                          double max_range, std::vector<double>& depth) const {
  impl_->raycast_image(origin, unit_directions, width, max_range, depth);
}

std::optional<Contact> World::sphere_contact(const Vector3d& center, double radius) const {
  const Nearest nearest = impl_->nearest_to_point(center);
  if (!(nearest.value - radius < 0.0)) return std::nullopt;
  return Contact{impl_->describe(nearest), impl_->closest_point(nearest, center), radius - nearest.value};
}

std::optional<Contact> World::segment_contact(const Vector3d& a, const Vector3d& b,
                                              double radius) const {
  const Nearest nearest = impl_->nearest_to_segment(a, b);
  if (!(nearest.value - radius < 0.0)) return std::nullopt;
  const Vector3d on_axis = a + nearest.t * (b - a);
  return Contact{impl_->describe(nearest), impl_->closest_point(nearest, on_axis),
                 radius - nearest.value};
}

std::size_t World::octomap_leaf_count() const { return impl_->leaves.size(); }

}  // namespace autotrans::scenario
