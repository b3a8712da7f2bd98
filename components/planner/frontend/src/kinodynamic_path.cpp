#include "autotrans/planner/kinodynamic_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace autotrans::planner {
namespace {

// The seed whose pieces end at `boundaries` (increasing times from 0 to the path's end).
MincoSeed seed_at_boundaries(const KinodynamicPath& path, const std::vector<double>& boundaries) {
  const double total = boundaries.back();
  const int pieces = static_cast<int>(boundaries.size()) - 1;
  MincoSeed seed;
  seed.start_state << path.position(0.0), path.velocity(0.0), path.acceleration(0.0);
  seed.end_state << path.position(total), path.velocity(total), path.acceleration(total);
  seed.intermediate_points.resize(3, pieces - 1);
  seed.durations.resize(pieces);
  for (int k = 0; k < pieces; ++k) {
    const double begin = boundaries[static_cast<std::size_t>(k)];
    seed.durations(k) = boundaries[static_cast<std::size_t>(k) + 1] - begin;
    if (k > 0) seed.intermediate_points.col(k - 1) = path.position(begin);
  }
  return seed;
}

}  // namespace

double KinodynamicPath::duration() const {
  double total = 0.0;
  for (const CubicSegment& segment : segments) total += segment.duration;
  return total;
}

const CubicSegment& KinodynamicPath::segment_at(double& t) const {
  if (segments.empty()) throw std::logic_error("KinodynamicPath: empty path");
  t = std::max(t, 0.0);
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    if (t < segments[i].duration) return segments[i];
    t -= segments[i].duration;
  }
  t = std::min(t, segments.back().duration);
  return segments.back();
}

Eigen::Vector3d KinodynamicPath::position(double t) const {
  const CubicSegment& segment = segment_at(t);
  return segment.position(t);
}

Eigen::Vector3d KinodynamicPath::velocity(double t) const {
  const CubicSegment& segment = segment_at(t);
  return segment.velocity(t);
}

Eigen::Vector3d KinodynamicPath::acceleration(double t) const {
  const CubicSegment& segment = segment_at(t);
  return segment.acceleration(t);
}

std::vector<PathWaypoint> KinodynamicPath::waypoints() const {
  std::vector<PathWaypoint> result;
  if (segments.empty()) return result;
  result.reserve(segments.size() + 1);
  double time = 0.0;
  result.push_back({0.0, segments.front().start_position, segments.front().start_velocity});
  for (const CubicSegment& segment : segments) {
    time += segment.duration;
    result.push_back({time, segment.position(segment.duration), segment.velocity(segment.duration)});
  }
  return result;
}

void PieceAllocation::validate() const {
  const auto require = [](bool ok, const char* field, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("PieceAllocation.") + field + " must be " + rule);
  };
  require(std::isfinite(near_duration) && near_duration > 0.0, "near_duration", "finite and > 0");
  require(std::isfinite(free_duration) && free_duration >= near_duration, "free_duration",
          "finite and >= near_duration");
  require(std::isfinite(near_clearance), "near_clearance", "finite");
  require(min_pieces >= 1, "min_pieces", ">= 1");
  require(max_pieces >= min_pieces, "max_pieces", ">= min_pieces");
  require(std::isfinite(shortest_duration) && shortest_duration >= 0.0 && shortest_duration <= near_duration,
          "shortest_duration", "finite and in [0, near_duration]");
}

MincoSeed allocate_minco_seed(const KinodynamicPath& path, const PieceAllocation& allocation,
                              const WholeBodyBubbles& bubbles, double gravity, const DistanceField& field) {
  allocation.validate();
  if (path.empty()) throw std::invalid_argument("allocate_minco_seed: path is empty");
  const double total = path.duration();
  const int intervals = std::max(1, static_cast<int>(std::ceil(total / 0.02)));
  const double step = total / intervals;
  // running[s]: integral of the density over [0, s step] (midpoint rule per interval).
  std::vector<double> running(static_cast<std::size_t>(intervals) + 1, 0.0);
  for (int s = 0; s < intervals; ++s) {
    const double t = (s + 0.5) * step;
    const double clearance = bubbles.min_surface_clearance(
        field, path.position(t), cable_direction(path.acceleration(t), gravity));
    const double density =
        clearance < allocation.near_clearance ? 1.0 / allocation.near_duration : 1.0 / allocation.free_duration;
    running[static_cast<std::size_t>(s) + 1] = running[static_cast<std::size_t>(s)] + density * step;
  }
  const double pieces_needed = running.back();
  const int pieces = std::clamp(static_cast<int>(std::ceil(pieces_needed - 1e-9)), allocation.min_pieces,
                                allocation.max_pieces);
  // Boundary k: the time where the running integral reaches k N / M (linear within an interval).
  std::vector<double> boundaries(static_cast<std::size_t>(pieces) + 1, 0.0);
  boundaries.back() = total;
  std::size_t s = 0;
  for (int k = 1; k < pieces; ++k) {
    const double level = pieces_needed * k / pieces;
    while (running[s + 1] < level) ++s;
    const double fraction = (level - running[s]) / (running[s + 1] - running[s]);
    boundaries[static_cast<std::size_t>(k)] = (static_cast<double>(s) + fraction) * step;
  }
  MincoSeed seed = seed_at_boundaries(path, boundaries);
  seed.durations = seed.durations.cwiseMax(allocation.shortest_duration);
  return seed;
}

}  // namespace autotrans::planner
