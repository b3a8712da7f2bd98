#include "voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

long g_steps=0, g_jumps=0, g_rays=0;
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

VoxelGrid::VoxelGrid(const std::vector<Aabb>& cubes, double resolution) : resolution_(resolution) {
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

bool VoxelGrid::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& inv_d,
                        double t_max, double& t_hit) const {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // Clip the ray to the grid's box.
  double t0 = 0.0, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    const double lo = origin_[i], hi = origin_[i] + size_[static_cast<std::size_t>(i)] * resolution_;
    if (d[i] == 0.0) {
      if (o[i] < lo || o[i] > hi) return false;
      continue;
    }
    double ta = (lo - o[i]) * inv_d[i], tb = (hi - o[i]) * inv_d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return false;

  int idx[3], step[3], n[3];
  double next[3];
  for (int i = 0; i < 3; ++i) {
    n[i] = size_[static_cast<std::size_t>(i)];
    const double u = (o[i] + t0 * d[i] - origin_[i]) / resolution_;
    idx[i] = std::clamp(static_cast<int>(std::floor(u)), 0, n[i] - 1);
    step[i] = d[i] > 0.0 ? 1 : (d[i] < 0.0 ? -1 : 0);
  }
  // Parameter at which the ray leaves voxel idx across axis i.
  const auto boundary = [&](int i) {
    if (step[i] == 0) return kInfinity;
    return (origin_[i] + (idx[i] + (step[i] > 0 ? 1 : 0)) * resolution_ - o[i]) * inv_d[i];
  };
  for (int i = 0; i < 3; ++i) next[i] = boundary(i);

  double t = t0;
  ++g_rays;
  for (;;) {
    const int k = free_[index(idx[0], idx[1], idx[2])];
    if (k == 0) {
      t_hit = t;
      return true;
    }
    if (k == 1) {
      ++g_steps;
      const int axis = next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2);
      t = std::max(t, next[axis]);
      if (t > t1) return false;
      idx[axis] += step[axis];
      if (idx[axis] < 0 || idx[axis] >= n[axis]) return false;
      next[axis] = boundary(axis);
      continue;
    }
    // Jump out of the free cube idx +- (k - 1) across its nearest face.
    ++g_jumps; const int r = k - 1;
    double exit = kInfinity;
    int axis = 0;
    for (int i = 0; i < 3; ++i) {
      if (step[i] == 0) continue;
      const int plane = step[i] > 0 ? idx[i] + r + 1 : idx[i] - r;
      const double te = (origin_[i] + plane * resolution_ - o[i]) * inv_d[i];
      if (te < exit) {
        exit = te;
        axis = i;
      }
    }
    t = std::max(t, exit);
    if (t > t1) return false;
    for (int i = 0; i < 3; ++i) {
      if (i == axis) continue;
      const double u = (o[i] + t * d[i] - origin_[i]) / resolution_;
      const int cube_lo = std::max(idx[i] - r, 0), cube_hi = std::min(idx[i] + r, n[i] - 1);
      idx[i] = std::clamp(static_cast<int>(std::floor(u)), cube_lo, cube_hi);
    }
    idx[axis] += step[axis] * k;
    if (idx[axis] < 0 || idx[axis] >= n[axis]) return false;
    for (int i = 0; i < 3; ++i) next[i] = boundary(i);
  }
}

}  // namespace autotrans::scenario
