#pragma once
// A C1 interpolant of an Esdf's voxel-centre values, for Ipopt's bubble constraints.
//
// Esdf::distance interpolates trilinearly: its gradient jumps across every voxel face,
// and an active bubble constraint sitting on such a kink keeps Ipopt's dual
// infeasibility from converging (the KKT conditions of a smooth NLP do not hold there).
// This class interpolates the same stored values with tensor-product Catmull-Rom cubics
// (per axis, nodes v_{-1}, v_0, v_1, v_2 around the cell, u in [0, 1) from v_0):
//   w_-1 = (-u^3 + 2u^2 - u)/2,   w_0 = (3u^3 - 5u^2 + 2)/2,
//   w_1  = (-3u^3 + 4u^2 + u)/2,  w_2 = (u^3 - u^2)/2,
// which reproduces the values at the voxel centres, has the central difference
// (v_1 - v_-1)/(2h) as its slope at each centre (shared by both neighbouring cells, so the
// interpolant is C1) and reproduces quadratics away from the grid's edge (Keys' cubic
// convolution, a = -1/2); stencil indices beyond the grid are
// clamped to its edge. It agrees with Esdf::distance at the voxel centres; between them
// the two differ by a small fraction of the resolution (the solve test bounds the gap
// at the solution's bubble centres).
// Points outside the box of the voxel centres: as Esdf (distance at the nearest point q
// of the box minus |p - q|). World frame, metres. Const, no allocation.
#include <Eigen/Core>

#include "autotrans/planner/esdf.hpp"

namespace autotrans::planner {

class SmoothDistance {
 public:
  explicit SmoothDistance(const Esdf& esdf) : esdf_(&esdf) {}
  // Interpolated signed distance [m] and its gradient (dimensionless).
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const;

 private:
  const Esdf* esdf_;
};

}  // namespace autotrans::planner
