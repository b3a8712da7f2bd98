#include "autotrans/planner/esdf.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::planner {

using Eigen::Vector3d;
using Eigen::Vector3i;

namespace {

// Grids above this many voxels are refused (a typo in a region must not eat the RAM).
constexpr double kMaxVoxels = 256.0 * 1024.0 * 1024.0;

struct Region {
  Vector3d origin;
  Eigen::Vector3i size;
};

// The grid on the global lattice (corners at integer multiples of h) whose centres
// cover [lo, hi] clipped to the bounds grown by one voxel (and grown to them where
// [lo, hi] reaches a face). Throws std::invalid_argument; changes nothing.
Region region_of(const WorldOccupancy& solids, const Vector3d& lo, const Vector3d& hi, const EsdfParams& params) {
  params.validate();
  if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("Esdf region: lo and hi must be finite");
  if ((lo.array() > hi.array()).any()) throw std::invalid_argument("Esdf region: lo above hi");
  const double h = params.resolution;
  // Where the region reaches a face of the bounds it is taken one voxel past it, so that
  // the outermost centres lie outside the bounds (occupied) and the field sees that face.
  // Clipping at the face alone lost it whenever the face fell on a voxel centre (a bound
  // at 3.45 m with h = 0.1 m: the last centre, 3.45, is inside and free, and the field
  // read +0.5 m at the face; trajectories then left the flight volume).
  const Vector3d grown_min = solids.bounds().min - Vector3d::Constant(h);
  const Vector3d grown_max = solids.bounds().max + Vector3d::Constant(h);
  const Vector3d clipped_lo = (lo.array() <= solids.bounds().min.array()).select(grown_min, lo.cwiseMax(grown_min));
  const Vector3d clipped_hi = (hi.array() >= solids.bounds().max.array()).select(grown_max, hi.cwiseMin(grown_max));
  if ((clipped_lo.array() > clipped_hi.array()).any()) {
    throw std::invalid_argument("Esdf region: [lo, hi] misses the scenario bounds");
  }
  // Voxel n has its centre at (n + 1/2) h: the first centre at or below lo, the last at or above hi.
  const Vector3d first = (clipped_lo / h).array() - 0.5;
  const Vector3d last = (clipped_hi / h).array() - 0.5;
  const Vector3d first_index = first.array().floor();
  const Vector3d count = (last.array().ceil() - first_index.array() + 1.0).max(2.0);
  if (count.prod() > kMaxVoxels) {
    throw std::invalid_argument("Esdf region: " + std::to_string(count.prod()) + " voxels, more than " +
                                std::to_string(kMaxVoxels));
  }
  return {first_index * h, count.cast<int>()};
}

void validate_grid(const OccupancyGrid& grid, const EsdfParams& params) {
  params.validate();
  grid.validate();
  if (grid.size.minCoeff() < 2) throw std::invalid_argument("OccupancyGrid.size: Esdf needs >= 2 voxels per axis");
}

}  // namespace

void EsdfParams::validate() const {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("EsdfParams.resolution: must be positive and finite (m)");
  }
  if (!(max_distance > 0.0) || !std::isfinite(max_distance)) {
    throw std::invalid_argument("EsdfParams.max_distance: must be positive and finite (m)");
  }
}

Esdf::Esdf(const scenario::World& world, const Vector3d& lo, const Vector3d& hi, const EsdfParams& params)
    : Esdf(WorldOccupancy(world), lo, hi, params) {}

Esdf::Esdf(const WorldOccupancy& solids, const Vector3d& lo, const Vector3d& hi, const EsdfParams& params) {
  rebuild(solids, lo, hi, params);
}

Esdf::Esdf(const OccupancyGrid& grid, const EsdfParams& params) { rebuild(grid, params); }

void Esdf::rebuild(const WorldOccupancy& solids, const Vector3d& lo, const Vector3d& hi, const EsdfParams& params) {
  const Region region = region_of(solids, lo, hi, params);
  region_.reset(region.origin, params.resolution, region.size);
  solids.rasterize(region_);
  build(region_, params.max_distance);
}

void Esdf::rebuild(const OccupancyGrid& grid, const EsdfParams& params) {
  validate_grid(grid, params);
  build(grid, params.max_distance);
}

void Esdf::build(const OccupancyGrid& grid, double max_distance) {
  origin_ = grid.origin;
  resolution_ = grid.resolution;
  inv_resolution_ = 1.0 / grid.resolution;
  size_ = grid.size;
  stride_y_ = static_cast<std::size_t>(size_.x());
  stride_z_ = stride_y_ * static_cast<std::size_t>(size_.y());
  first_center_ = origin_.array() + 0.5 * resolution_;
  last_center_ = origin_ + (size_.cast<double>().array() - 0.5).matrix() * resolution_;

  const std::array<int, 3> dims{size_.x(), size_.y(), size_.z()};
  // Voxel distances D with D h - h/2 >= max_distance end up clamped: only smaller ones
  // need to be exact.
  const double clamped_from = (max_distance + 0.5 * resolution_) * inv_resolution_;
  const auto cap = static_cast<float>(clamped_from * clamped_from);
  // to the nearest occupied centre, then to the nearest free centre
  squared_distance_transform(grid.occupied, true, dims, values_, cap, transform_scratch_);
  squared_distance_transform(grid.occupied, false, dims, to_free_, cap, transform_scratch_);
  // v = D_occ - h/2 on free centres, -(D_free - h/2) on occupied ones (see the header),
  // clamped; D = sqrt(squared voxel distance) * h, infinite when the set is empty.
  const float h = static_cast<float>(resolution_), half = 0.5f * h, limit = static_cast<float>(max_distance);
  for (std::size_t n = 0; n < values_.size(); ++n) {
    const float value = grid.occupied[n] != 0 ? half - std::sqrt(to_free_[n]) * h : std::sqrt(values_[n]) * h - half;
    values_[n] = std::clamp(value, -limit, limit);
  }
}

double Esdf::interpolate(const Vector3d& q, Vector3d* gradient) const {
  // Continuous index: voxel centres at integers; cell (i, j, k) spans [i, i + 1] etc.
  const Vector3d u = (q - first_center_) * inv_resolution_;
  const int i = std::min(static_cast<int>(u.x()), size_.x() - 2);
  const int j = std::min(static_cast<int>(u.y()), size_.y() - 2);
  const int k = std::min(static_cast<int>(u.z()), size_.z() - 2);
  const double tx = u.x() - i, ty = u.y() - j, tz = u.z() - k;
  const float* base = values_.data() + index(i, j, k);
  const auto at = [&](std::size_t dx, std::size_t dy, std::size_t dz) {
    return static_cast<double>(base[dx + stride_y_ * dy + stride_z_ * dz]);
  };
  // Trilinear interpolant v(t) = sum over corners of prod (t or 1 - t) * value: lerp
  // along x on the four x-edges, then along y, then z.
  const double dx00 = at(1, 0, 0) - at(0, 0, 0), dx10 = at(1, 1, 0) - at(0, 1, 0);
  const double dx01 = at(1, 0, 1) - at(0, 0, 1), dx11 = at(1, 1, 1) - at(0, 1, 1);
  const double e00 = at(0, 0, 0) + tx * dx00, e10 = at(0, 1, 0) + tx * dx10;
  const double e01 = at(0, 0, 1) + tx * dx01, e11 = at(0, 1, 1) + tx * dx11;
  const double f0 = e00 + ty * (e10 - e00), f1 = e01 + ty * (e11 - e01);
  if (gradient != nullptr) {
    // dv/dt by the product rule on the same lerps; dv/dq = dv/dt / h.
    const double dv_dx = (1.0 - tz) * (dx00 + ty * (dx10 - dx00)) + tz * (dx01 + ty * (dx11 - dx01));
    const double dv_dy = (1.0 - tz) * (e10 - e00) + tz * (e11 - e01);
    const double dv_dz = f1 - f0;
    *gradient = Vector3d(dv_dx, dv_dy, dv_dz) * inv_resolution_;
  }
  return f0 + tz * (f1 - f0);
}

double Esdf::distance(const Vector3d& p) const {
  const Vector3d q = p.cwiseMax(first_center_).cwiseMin(last_center_);
  return interpolate(q, nullptr) - (p - q).norm();
}

double Esdf::distance(const Vector3d& p, Vector3d& gradient) const {
  const Vector3d q = p.cwiseMax(first_center_).cwiseMin(last_center_);
  const double value = interpolate(q, &gradient);
  const Vector3d offset = p - q;
  const double outside = offset.norm();
  if (outside == 0.0) return value;
  // Outside the box of centres: v(q(p)) - |p - q(p)|; q is constant along clamped axes.
  for (int a = 0; a < 3; ++a) {
    if (offset[a] != 0.0) gradient[a] = 0.0;
  }
  gradient -= offset / outside;
  return value - outside;
}

}  // namespace autotrans::planner
