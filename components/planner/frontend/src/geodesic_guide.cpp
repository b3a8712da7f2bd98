#include "autotrans/planner/geodesic_guide.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::planner {
namespace {

constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();
constexpr float kBlocked = -std::numeric_limits<float>::infinity();

}  // namespace

void GeodesicGuideParams::validate() const {
  const auto require = [](bool ok, const char* field, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("GeodesicGuideParams.") + field + " must be " + rule);
  };
  require(std::isfinite(resolution) && resolution > 0.0, "resolution", "finite and > 0");
  require(std::isfinite(margin) && margin >= 0.0, "margin", "finite and >= 0");
  require(std::isfinite(min_clearance) && min_clearance >= 0.0, "min_clearance", "finite and >= 0");
  for (const GuidePoint& point : body) {
    require(std::isfinite(point.height), "body.height", "finite");
    require(std::isfinite(point.clearance) && point.clearance >= 0.0, "body.clearance", "finite and >= 0");
  }
}

// Storage is padded by one blocked cell on every side, so that a move never needs a
// bounds test: a neighbour outside the box is a padding cell, and padding is blocked.
std::size_t GeodesicGuide::index(int x, int y, int z) const {
  return static_cast<std::size_t>(x + 1) +
         static_cast<std::size_t>(padded_.x()) *
             (static_cast<std::size_t>(y + 1) + static_cast<std::size_t>(padded_.y()) * static_cast<std::size_t>(z + 1));
}

void GeodesicGuide::build(const DistanceField& field, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          const Eigen::Vector3d& goal, const GeodesicGuideParams& params) {
  params.validate();
  if (!lo.allFinite() || !hi.allFinite() || !(hi.array() >= lo.array()).all()) {
    throw std::invalid_argument("GeodesicGuide::build: the box [lo, hi] is empty or not finite");
  }
  resolution_ = params.resolution;
  size_ = ((hi - lo) / resolution_).array().floor().cast<int>() + 1;
  if (static_cast<double>(size_.cast<double>().prod()) > 5.0e7) {
    throw std::invalid_argument("GeodesicGuide::build: more than 5e7 cells; raise the resolution");
  }
  origin_ = lo;
  padded_ = size_.array() + 2;
  const std::size_t cells = static_cast<std::size_t>(padded_.prod());
  centre_distance_.assign(cells, kBlocked);
  excess_.assign(cells, kBlocked);
  lowest_.assign(cells, kBlocked);
  const GuidePoint single{0.0, params.min_clearance};
  const GuidePoint* body = params.body.empty() ? &single : params.body.data();
  const std::size_t body_points = params.body.empty() ? 1 : params.body.size();
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        const Eigen::Vector3d at = origin_ + resolution_ * Eigen::Vector3d(x, y, z);
        const double at_centre = field.distance(at);
        double excess = std::numeric_limits<double>::infinity(), lowest = excess;
        for (std::size_t k = 0; k < body_points && excess >= 0.0; ++k) {
          const double distance =
              body[k].height == 0.0 ? at_centre : field.distance(at + Eigen::Vector3d(0.0, 0.0, body[k].height));
          excess = std::min(excess, distance - body[k].clearance);
          lowest = std::min(lowest, distance);
        }
        const std::size_t cell = index(x, y, z);
        centre_distance_[cell] = static_cast<float>(at_centre);
        excess_[cell] = static_cast<float>(excess);
        lowest_[cell] = static_cast<float>(lowest);
      }
    }
  }
  goal_index_ = ((goal - origin_) / resolution_).array().round().cast<int>().min(size_.array() - 1).max(0);
  propagate();
}

void GeodesicGuide::use_single_point(double min_clearance) {
  if (!std::isfinite(min_clearance) || min_clearance < 0.0) {
    throw std::invalid_argument("GeodesicGuide::use_single_point: min_clearance must be finite and >= 0");
  }
  for (std::size_t cell = 0; cell < centre_distance_.size(); ++cell) {
    excess_[cell] = static_cast<float>(double(centre_distance_[cell]) - min_clearance);  // padding stays -inf
    lowest_[cell] = centre_distance_[cell];
  }
  if (!centre_distance_.empty()) propagate();
}

void GeodesicGuide::propagate() {
  values_.assign(excess_.size(), kUnreached);
  if (buckets_.size() != kBuckets) buckets_.resize(kBuckets);
  // The 26 moves; lengths in units of h / kUnitsPerCell, rounded (1, sqrt 2, sqrt 3 ->
  // 16, 23, 28: at most 1.6 % long), so Dijkstra runs on a bucket queue (Dial).
  struct Move {
    std::ptrdiff_t offset;
    std::uint32_t units;
    float half_length;  // m
  };
  Move moves[26];
  int count = 0;
  const std::ptrdiff_t stride_y = padded_.x(), stride_z = static_cast<std::ptrdiff_t>(padded_.x()) * padded_.y();
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const double length = std::sqrt(double(dx * dx + dy * dy + dz * dz));
        moves[count++] = {dx + stride_y * dy + stride_z * dz,
                          static_cast<std::uint32_t>(std::lround(length * kUnitsPerCell)),
                          static_cast<float>(0.5 * length * resolution_)};
      }
    }
  }

  const std::size_t goal_cell = index(goal_index_.x(), goal_index_.y(), goal_index_.z());
  reachable_ = 0;
  for (auto& bucket : buckets_) bucket.clear();
  if (excess_[goal_cell] < 0.0f) return;
  values_[goal_cell] = 0;
  buckets_[0].push_back(static_cast<std::int32_t>(goal_cell));
  std::size_t pending = 1;
  for (std::uint32_t level = 0; pending > 0; ++level) {
    std::vector<std::int32_t>& bucket = buckets_[level % kBuckets];
    // New entries never land in the current bucket (every move has >= 16 units).
    for (std::size_t k = 0; k < bucket.size(); ++k) {
      --pending;
      const std::size_t cell = static_cast<std::size_t>(bucket[k]);
      if (values_[cell] != level) continue;  // stale: improved since it was queued
      ++reachable_;
      const float here = lowest_[cell];
      for (int m = 0; m < count; ++m) {
        const Move& move = moves[m];
        const std::size_t next = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cell) + move.offset);
        if (excess_[next] < 0.0f || here < move.half_length || lowest_[next] < move.half_length) continue;
        const std::uint32_t value = level + move.units;
        if (value < values_[next]) {
          values_[next] = value;
          buckets_[value % kBuckets].push_back(static_cast<std::int32_t>(next));
          ++pending;
        }
      }
    }
    bucket.clear();
  }
}

double GeodesicGuide::distance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (values_.empty()) return best;
  // The corners of the cell of centres around p: a point next to a wall may have an
  // untraversable nearest centre but a traversable one a cell away.
  const Eigen::Vector3d u = (p - origin_) / resolution_;
  const Eigen::Vector3d lower = u.array().floor();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d corner_index = lower + Eigen::Vector3d(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    if (!((corner_index.array() >= 0.0).all() && (corner_index.array() < size_.cast<double>().array()).all())) {
      continue;
    }
    const Eigen::Vector3i c = corner_index.cast<int>();
    const std::uint32_t value = values_[index(c.x(), c.y(), c.z())];
    if (value == kUnreached) continue;
    const Eigen::Vector3d centre = origin_ + resolution_ * corner_index;
    best = std::min(best, value * (resolution_ / kUnitsPerCell) + (p - centre).norm());
  }
  return best;
}

}  // namespace autotrans::planner
