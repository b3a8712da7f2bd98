#include "voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace autotrans::scenario {

namespace {

constexpr std::uint8_t kFar = 255;

}  // namespace

void chessboard_distance_transform(std::vector<std::uint8_t>& cells, const std::array<int, 3>& size) {
  // Work on a copy padded by one free cell per side, so neighbours need no checks.
  const std::ptrdiff_t sx = size[0] + 2, sy = size[1] + 2, sz = size[2] + 2;
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(sx * sy * sz), kFar);
  const auto at = [&](std::ptrdiff_t i, std::ptrdiff_t j, std::ptrdiff_t k) {
    return ((k + 1) * sy + (j + 1)) * sx + (i + 1);
  };
  const auto cell = [&](std::ptrdiff_t i, std::ptrdiff_t j, std::ptrdiff_t k) {
    return static_cast<std::size_t>((k * size[1] + j) * size[0] + i);
  };
  for (std::ptrdiff_t k = 0; k < size[2]; ++k)
    for (std::ptrdiff_t j = 0; j < size[1]; ++j)
      for (std::ptrdiff_t i = 0; i < size[0]; ++i) padded[static_cast<std::size_t>(at(i, j, k))] = cells[cell(i, j, k)];

  // The 13 neighbours that precede a cell in raster order (z, then y, then x).
  std::array<std::ptrdiff_t, 13> before{};
  int n = 0;
  for (int dz = -1; dz <= 0; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::ptrdiff_t offset = (dz * sy + dy) * sx + dx;
        if (offset < 0) before[static_cast<std::size_t>(n++)] = offset;
      }

  const auto relax = [&](std::ptrdiff_t p, std::ptrdiff_t sign) {
    int best = padded[static_cast<std::size_t>(p)];
    if (best == 0) return;
    for (const std::ptrdiff_t offset : before) {
      best = std::min(best, padded[static_cast<std::size_t>(p + sign * offset)] + 1);
    }
    padded[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(std::min(best, int{kFar}));
  };
  for (std::ptrdiff_t k = 0; k < size[2]; ++k)
    for (std::ptrdiff_t j = 0; j < size[1]; ++j)
      for (std::ptrdiff_t i = 0; i < size[0]; ++i) relax(at(i, j, k), 1);
  for (std::ptrdiff_t k = size[2] - 1; k >= 0; --k)
    for (std::ptrdiff_t j = size[1] - 1; j >= 0; --j)
      for (std::ptrdiff_t i = size[0] - 1; i >= 0; --i) relax(at(i, j, k), -1);

  for (std::ptrdiff_t k = 0; k < size[2]; ++k)
    for (std::ptrdiff_t j = 0; j < size[1]; ++j)
      for (std::ptrdiff_t i = 0; i < size[0]; ++i) cells[cell(i, j, k)] = padded[static_cast<std::size_t>(at(i, j, k))];
}

VoxelGrid::VoxelGrid(const std::vector<Aabb>& cubes, double resolution)
    : resolution_(resolution), inv_resolution_(1.0 / resolution) {
  if (cubes.empty() || !(resolution > 0.0)) throw std::invalid_argument("VoxelGrid: no cubes");
  Eigen::Vector3d lo = cubes.front().lo, hi = cubes.front().hi;
  for (const Aabb& cube : cubes) {
    lo = lo.cwiseMin(cube.lo);
    hi = hi.cwiseMax(cube.hi);
  }
  origin_ = lo;
  for (int i = 0; i < 3; ++i) size_[static_cast<std::size_t>(i)] = static_cast<int>(std::lround((hi[i] - lo[i]) / resolution));
  free_.assign(static_cast<std::size_t>(size_[0]) * static_cast<std::size_t>(size_[1]) *
                   static_cast<std::size_t>(size_[2]),
               kFar);
  for (const Aabb& cube : cubes) {
    std::array<int, 3> first{}, count{};
    for (int i = 0; i < 3; ++i) {
      first[static_cast<std::size_t>(i)] = static_cast<int>(std::lround((cube.lo[i] - origin_[i]) / resolution));
      count[static_cast<std::size_t>(i)] = static_cast<int>(std::lround((cube.hi[i] - cube.lo[i]) / resolution));
    }
    for (int k = first[2]; k < first[2] + count[2]; ++k)
      for (int j = first[1]; j < first[1] + count[1]; ++j)
        for (int i = first[0]; i < first[0] + count[0]; ++i) free_[index(i, j, k)] = 0;
  }
  chessboard_distance_transform(free_, size_);
}

bool VoxelGrid::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                        double& t_hit) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // Voxel coordinates: u(t) = u0 + t du, voxel idx spans [idx, idx + 1) on each axis.
  double u0[3], du[3], inv[3], never[3];
  int step[3], side[3], n[3];
  double t0 = 0.0, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    n[i] = size_[static_cast<std::size_t>(i)];
    u0[i] = (o[i] - origin_[i]) * inv_resolution_;
    du[i] = d[i] * inv_resolution_;
    step[i] = d[i] > 0.0 ? 1 : (d[i] < 0.0 ? -1 : 0);
    side[i] = d[i] > 0.0 ? 1 : 0;
    // t of plane P on axis i: (P - u0) inv + never; never is infinite where the ray
    // is parallel to the planes (and inv 0 there, so no 0 * inf).
    inv[i] = step[i] == 0 ? 0.0 : 1.0 / du[i];
    never[i] = step[i] == 0 ? kInfinity : 0.0;
    // Clip to the grid's box [0, n].
    if (step[i] == 0) {
      if (u0[i] < 0.0 || u0[i] > n[i]) return false;
      continue;
    }
    double ta = -u0[i] * inv[i], tb = (n[i] - u0[i]) * inv[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;

  int idx[3];
  for (int i = 0; i < 3; ++i) {
    // Truncation is floor here: clamped below at 0.
    idx[i] = std::clamp(static_cast<int>(u0[i] + t0 * du[i]), 0, n[i] - 1);
  }
  double t = t0;
  for (;;) {
    const int k = free_[index(idx[0], idx[1], idx[2])];
    if (k == 0) {
      t_hit = t;
      return true;
    }
    // The cube idx +- r is free; leave it across its nearest face (r = 0: one voxel
    // step of the classic walk).
    const int r = k - 1;
    double exit[3];
    for (int i = 0; i < 3; ++i) exit[i] = (idx[i] + side[i] + step[i] * r - u0[i]) * inv[i] + never[i];
    const int axis = exit[0] <= exit[1] ? (exit[0] <= exit[2] ? 0 : 2) : (exit[1] <= exit[2] ? 1 : 2);
    t = std::max(t, exit[axis]);
    if (t > t1) return false;
    const int entered = idx[axis] + step[axis] * k;
    if (entered < 0 || entered >= n[axis]) return false;
    // Elsewhere the ray is still within the cube's extent (clamped against rounding).
    for (int i = 0; i < 3; ++i) {
      const int lo = std::max(idx[i] - r, 0), hi = std::min(idx[i] + r, n[i] - 1);
      idx[i] = std::clamp(static_cast<int>(u0[i] + t * du[i]), lo, hi);
    }
    idx[axis] = entered;
  }
}

}  // namespace autotrans::scenario
