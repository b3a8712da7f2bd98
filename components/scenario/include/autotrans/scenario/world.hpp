// The solid geometry of a Scenario, for collision checks, clearance and a simulated
// depth camera. World frame (x forward, y left, z up), metres.
//
// Solids: every obstacle (boxes, turned boxes, vertical cylinders, spheres: exact
// shapes; an OctoMap obstacle: each occupied leaf as an axis-aligned cube of the
// leaf's size, shifted by the offset) and everything outside `bounds`.
//
// Distances are the minimum over solids of each solid's signed distance sd_i:
// outside every solid that is the exact Euclidean distance to their union; inside,
// it is minus the largest penetration depth into a single solid (equal to the depth
// into the union wherever solids do not overlap). Bounding-volume hierarchies over
// the obstacles and over the OctoMap leaves prune the minimum, and a chessboard
// distance grid of the leaves lets rays skip free space, so a query costs
// microseconds for 100k+ leaves. Queries are const, allocate nothing and may run
// concurrently; copies share the (immutable) geometry.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autotrans/scenario/scenario.hpp"

namespace autotrans::scenario {

// Where a body touches a solid, for crash reports.
struct Contact {
  // "bounds", "obstacle 3 (box)", "obstacle 4 (octomap leaf at (1.240, 0.360, 0.040))";
  // obstacle indices count from 0 in file order.
  std::string obstacle;
  // Point of that solid nearest the body's centre (sphere) or axis (segment); the
  // centre or axis point itself when it is inside the solid. World frame, m.
  Eigen::Vector3d point;
  double depth;  // penetration, m, > 0
};

class World {
 public:
  // Reads the OctoMap files of `scenario` (.bt: OcTree::readBinary; .ot:
  // AbstractOcTree::read of an OcTree, ColorOcTree or OcTreeStamped). Throws
  // ScenarioError when the scenario is invalid or a file cannot be read.
  explicit World(Scenario scenario);

  const Scenario& scenario() const;

  // min_i sd_i(p), m: > 0 free, < 0 inside a solid (also outside the bounds).
  double signed_distance(const Eigen::Vector3d& p) const;

  // min over the segment a-b of signed_distance, m (<= 0 when it meets a solid).
  // Exact per solid (see signed_distance) for boxes, spheres and leaf cubes; for a
  // cylinder to 1e-12 m.
  double segment_clearance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // Distance along the ray o + t d (|d| = 1) to the first solid, if within
  // max_range (m); 0 when the origin is inside a solid. Rays always end at the
  // bounds, so nullopt only means "beyond max_range".
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_direction,
                                double max_range) const;

  // The rays of an image from one origin: unit_directions row by row, `width` per
  // row. depth[k] is what raycast(origin, unit_directions[k], max_range) returns,
  // -1 for nullopt. Faster for many coherent rays (a depth frame): tiles of rays
  // share a culled list of candidate solids. Resizes depth (allocates only then).
  void raycast_image(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& unit_directions, int width,
                     double max_range, std::vector<double>& depth) const;

  // Contact of a sphere (centre, radius) with the deepest-reaching solid, if its
  // clearance signed_distance(centre) - radius is below 0.
  std::optional<Contact> sphere_contact(const Eigen::Vector3d& center, double radius) const;

  // Contact of a capsule (segment a-b swept by radius; radius 0: the segment itself),
  // if segment_clearance(a, b) - radius is below 0.
  std::optional<Contact> segment_contact(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         double radius = 0.0) const;

  // Occupied OctoMap leaves over all octomap obstacles.
  std::size_t octomap_leaf_count() const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace autotrans::scenario
