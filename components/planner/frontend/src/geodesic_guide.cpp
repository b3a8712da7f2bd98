#include "autotrans/planner/geodesic_guide.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::planner {
namespace {

constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();

}  // namespace

void GeodesicGuideParams::validate() const {
  const auto require = [](bool ok, const char* field, const char* rule) {
    if (!ok) throw std::invalid_argument(std::string("GeodesicGuideParams.") + field + " must be " + rule);
  };
  require(std::isfinite(resolution) && resolution > 0.0, "resolution", "finite and > 0");
  require(std::isfinite(margin) && margin >= 0.0, "margin", "finite and >= 0");
  require(std::isfinite(min_clearance) && min_clearance >= 0.0, "min_clearance", "finite and >= 0");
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
  const std::size_t cells = static_cast<std::size_t>(size_.prod());
  clearance_.resize(cells);
  values_.assign(cells, kUnreached);
  if (buckets_.size() != kBuckets) buckets_.resize(kBuckets);
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        const std::int64_t cell = x + static_cast<std::int64_t>(size_.x()) * (y + static_cast<std::int64_t>(size_.y()) * z);
        clearance_[static_cast<std::size_t>(cell)] = static_cast<float>(field.distance(centre(cell)));
      }
    }
  }

  // The 26 moves; lengths in units of h / kUnitsPerCell, rounded (1, sqrt 2, sqrt 3 ->
  // 16, 23, 28: at most 1.6 % long), so Dijkstra runs on a bucket queue (Dial).
  struct Move {
    std::int64_t offset;
    int dx, dy, dz;
    std::uint32_t units;
    float half_length;  // m
  };
  Move moves[26];
  int count = 0;
  const std::int64_t stride_y = size_.x(), stride_z = static_cast<std::int64_t>(size_.x()) * size_.y();
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const double length = std::sqrt(double(dx * dx + dy * dy + dz * dz));
        moves[count++] = {dx + stride_y * dy + stride_z * dz, dx, dy, dz,
                          static_cast<std::uint32_t>(std::lround(length * kUnitsPerCell)),
                          static_cast<float>(0.5 * length * resolution_)};
      }
    }
  }

  const Eigen::Vector3i goal_index =
      ((goal - origin_) / resolution_).array().round().cast<int>().min(size_.array() - 1).max(0);
  const std::int64_t goal_cell = goal_index.x() + stride_y * goal_index.y() + stride_z * goal_index.z();
  const float min_clearance = static_cast<float>(params.min_clearance);
  reachable_ = 0;
  for (auto& bucket : buckets_) bucket.clear();
  if (clearance_[static_cast<std::size_t>(goal_cell)] < min_clearance) return;
  values_[static_cast<std::size_t>(goal_cell)] = 0;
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
      const int x = static_cast<int>(static_cast<std::int64_t>(cell) % stride_y);
      const int y = static_cast<int>((static_cast<std::int64_t>(cell) / stride_y) % size_.y());
      const int z = static_cast<int>(static_cast<std::int64_t>(cell) / stride_z);
      const float here = clearance_[cell];
      for (int m = 0; m < count; ++m) {
        const Move& move = moves[m];
        const int nx = x + move.dx, ny = y + move.dy, nz = z + move.dz;
        if (nx < 0 || ny < 0 || nz < 0 || nx >= size_.x() || ny >= size_.y() || nz >= size_.z()) continue;
        const std::size_t next = static_cast<std::size_t>(static_cast<std::int64_t>(cell) + move.offset);
        const float needed = std::max(min_clearance, move.half_length);
        if (here < needed || clearance_[next] < needed) continue;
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

Eigen::Vector3d GeodesicGuide::centre(std::int64_t cell) const {
  const std::int64_t x = cell % size_.x(), y = (cell / size_.x()) % size_.y(), z = cell / (static_cast<std::int64_t>(size_.x()) * size_.y());
  return origin_ + resolution_ * Eigen::Vector3d(double(x), double(y), double(z));
}

double GeodesicGuide::distance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (values_.empty()) return best;
  // The corners of the cell of centres around p: a point next to a wall may have an
  // untraversable nearest centre but a traversable one a cell away.
  const Eigen::Vector3d u = (p - origin_) / resolution_;
  const Eigen::Vector3d lower = u.array().floor();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d index = lower + Eigen::Vector3d(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    if (!((index.array() >= 0.0).all() && (index.array() < size_.cast<double>().array()).all())) continue;
    const std::int64_t cell = static_cast<std::int64_t>(index.x()) +
                              static_cast<std::int64_t>(size_.x()) *
                                  (static_cast<std::int64_t>(index.y()) + static_cast<std::int64_t>(size_.y()) * static_cast<std::int64_t>(index.z()));
    const std::uint32_t value = values_[static_cast<std::size_t>(cell)];
    if (value == kUnreached) continue;
    best = std::min(best, value * (resolution_ / kUnitsPerCell) + (p - centre(cell)).norm());
  }
  return best;
}

}  // namespace autotrans::planner
