#include "smooth_distance.hpp"

#include <algorithm>
#include <cmath>

namespace autotrans::planner {

namespace {

struct AxisStencil {
  int first;                  // index of node v_-1 (unclamped)
  Eigen::Vector4d weight;     // w_-1 .. w_2 at u
  Eigen::Vector4d slope;      // d w / d u
};

// Catmull-Rom weights of the header at fractional voxel coordinate g (centres at
// integers), for a grid of `count` >= 2 centres; g must lie in [0, count - 1].
AxisStencil stencil(double g, int count) {
  const int cell = std::clamp(static_cast<int>(std::floor(g)), 0, count - 2);
  const double u = g - cell;
  const double u2 = u * u, u3 = u2 * u;
  AxisStencil s;
  s.first = cell - 1;
  s.weight << 0.5 * (-u3 + 2.0 * u2 - u), 0.5 * (3.0 * u3 - 5.0 * u2 + 2.0),
      0.5 * (-3.0 * u3 + 4.0 * u2 + u), 0.5 * (u3 - u2);
  s.slope << 0.5 * (-3.0 * u2 + 4.0 * u - 1.0), 0.5 * (9.0 * u2 - 10.0 * u),
      0.5 * (-9.0 * u2 + 8.0 * u + 1.0), 0.5 * (3.0 * u2 - 2.0 * u);
  return s;
}

}  // namespace

double SmoothDistance::distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const {
  const Esdf& esdf = *esdf_;
  const Eigen::Vector3i size = esdf.size();
  const double h = esdf.resolution();
  const Eigen::Vector3d first = esdf.voxel_center(0, 0, 0);
  const Eigen::Vector3d last = esdf.voxel_center(size.x() - 1, size.y() - 1, size.z() - 1);
  const Eigen::Vector3d q = p.cwiseMax(first).cwiseMin(last);
  const Eigen::Vector3d g = (q - first) / h;

  const AxisStencil sx = stencil(g.x(), size.x());
  const AxisStencil sy = stencil(g.y(), size.y());
  const AxisStencil sz = stencil(g.z(), size.z());
  double value = 0.0;
  Eigen::Vector3d by_g = Eigen::Vector3d::Zero();
  for (int c = 0; c < 4; ++c) {
    const int k = std::clamp(sz.first + c, 0, size.z() - 1);
    for (int b = 0; b < 4; ++b) {
      const int j = std::clamp(sy.first + b, 0, size.y() - 1);
      for (int a = 0; a < 4; ++a) {
        const int i = std::clamp(sx.first + a, 0, size.x() - 1);
        const double v = esdf.voxel_value(i, j, k);
        value += sx.weight(a) * sy.weight(b) * sz.weight(c) * v;
        by_g.x() += sx.slope(a) * sy.weight(b) * sz.weight(c) * v;
        by_g.y() += sx.weight(a) * sy.slope(b) * sz.weight(c) * v;
        by_g.z() += sx.weight(a) * sy.weight(b) * sz.slope(c) * v;
      }
    }
  }
  gradient = by_g / h;
  // Outside the box of centres: distance(q) - |p - q|; clamped axes carry no gradient of q.
  const Eigen::Vector3d outside = p - q;
  const double gap = outside.norm();
  if (gap > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      if (outside(axis) != 0.0) gradient(axis) = 0.0;
    }
    gradient -= outside / gap;
    value -= gap;
  }
  return value;
}

}  // namespace autotrans::planner
