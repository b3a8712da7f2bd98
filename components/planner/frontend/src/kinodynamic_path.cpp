#include "autotrans/planner/kinodynamic_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace autotrans::planner {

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

MincoSeed resample_for_minco(const KinodynamicPath& path, int piece_count) {
  if (path.empty()) throw std::invalid_argument("resample_for_minco: path is empty");
  if (piece_count < 1) throw std::invalid_argument("resample_for_minco: piece_count must be >= 1");
  const double total = path.duration();
  const double piece = total / piece_count;
  MincoSeed seed;
  seed.start_state << path.position(0.0), path.velocity(0.0), path.acceleration(0.0);
  seed.end_state << path.position(total), path.velocity(total), path.acceleration(total);
  seed.intermediate_points.resize(3, piece_count - 1);
  for (int i = 1; i < piece_count; ++i) seed.intermediate_points.col(i - 1) = path.position(i * piece);
  seed.durations = Eigen::VectorXd::Constant(piece_count, piece);
  return seed;
}

int piece_count_for_duration(const KinodynamicPath& path, double target_piece_duration) {
  if (!(target_piece_duration > 0.0)) {
    throw std::invalid_argument("piece_count_for_duration: target_piece_duration must be > 0");
  }
  return std::max(1, static_cast<int>(std::ceil(path.duration() / target_piece_duration)));
}

}  // namespace autotrans::planner
