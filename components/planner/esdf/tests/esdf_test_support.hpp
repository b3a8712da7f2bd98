// Scenes and comparisons shared by the ESDF tests.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner::testing {

// The header's bound on |distance(p) - sd(p)| for resolved geometry: (3 sqrt(3) - 1)/2 h.
inline double resolved_error_bound(double resolution) { return 0.5 * (3.0 * std::sqrt(3.0) - 1.0) * resolution; }

// A 6 x 5 x 3 m room with the given obstacles.
inline scenario::World room_world(std::vector<scenario::Obstacle> obstacles) {
  scenario::Scenario s;
  s.name = "esdf-test";
  s.bounds = {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(6.0, 5.0, 3.0)};
  s.start.payload = Eigen::Vector3d(0.3, 0.3, 0.3);
  s.goal.payload = Eigen::Vector3d(5.7, 4.7, 2.7);
  s.obstacles = std::move(obstacles);
  return scenario::World(std::move(s));
}

struct Comparison {
  double max_error = 0.0;   // max |esdf - sd| over the samples, m
  double mean_error = 0.0;  // m
  int samples = 0;
};

// |esdf.distance(p) - world.signed_distance(p)| at uniform random points of [lo, hi],
// counting only points with |sd| <= max_abs_sd (a local grid cannot see solids beyond
// its faces: keep [lo, hi] that far inside it).
inline Comparison compare_with_world(const Esdf& esdf, const scenario::World& world, const Eigen::Vector3d& lo,
                                     const Eigen::Vector3d& hi, int samples, unsigned seed,
                                     double max_abs_sd = 1e300) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Comparison result;
  for (int n = 0; n < samples; ++n) {
    const Eigen::Vector3d p = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    const double sd = world.signed_distance(p);
    if (std::abs(sd) > max_abs_sd) continue;
    const double error = std::abs(esdf.distance(p) - sd);
    result.max_error = std::max(result.max_error, error);
    result.mean_error += error;
    ++result.samples;
  }
  if (result.samples > 0) result.mean_error /= result.samples;
  return result;
}

}  // namespace autotrans::planner::testing
