// Exact distance, ray and segment formulas for one convex solid in its own frame.
//
// Frames: every function takes points already expressed relative to the solid's
// centre (and, for a turned box, rotated into the box's axes). Units: metres.
// Signed distance sd(p): > 0 outside (Euclidean distance to the solid), < 0 inside
// (minus the distance to the surface). For a convex solid sd is a convex function,
// so along a segment x(t) = a + t (b - a), t in [0, 1], g(t) = sd(x(t)) is convex;
// the segment functions minimise g exactly (boxes, spheres) or to 1e-13 in t
// (the rim case of a cylinder). Nothing here allocates.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace autotrans::scenario::geometry {

using Eigen::Vector3d;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Minimum of g(t) = sd(a + t (b - a)) over t in [0, 1], and where.
struct SegmentMinimum {
  double clearance;
  double t;
};

// ---- Box [-h, h] (h: half edge lengths) ----

// sd = |max(q, 0)| + min(max_i q_i, 0), q = |p| - h (Quilez, "distance functions").
inline double box_signed_distance(const Vector3d& p, const Vector3d& h) {
  const Vector3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// Nearest point of the solid box to p (p itself when inside).
inline Vector3d box_closest_point(const Vector3d& p, const Vector3d& h) {
  return p.cwiseMax(-h).cwiseMin(h);
}

// Entry and exit parameters of the line o + t d through the closed box (slab
// method, Kay & Kajiya 1986). False when the line misses.
inline bool box_ray_interval(const Vector3d& o, const Vector3d& d, const Vector3d& h,
                             double& t_in, double& t_out) {
  double lo = -kInfinity, hi = kInfinity;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (std::abs(o[i]) > h[i]) return false;
      continue;
    }
    double t1 = (-h[i] - o[i]) / d[i];
    double t2 = (h[i] - o[i]) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
  }
  if (lo > hi) return false;
  t_in = lo;
  t_out = hi;
  return true;
}

// Segment a-b against the box. Segment inside: g is the maximum of the six linear
// functions s (a_i + t u_i) - h_i, its minimum is at an end of the clipped interval
// or where two of them cross. Segment outside: g^2 is piecewise quadratic between
// the (at most six) parameters where a coordinate crosses +-h_i; each piece is
// minimised in closed form.
SegmentMinimum box_segment_minimum(const Vector3d& a, const Vector3d& b, const Vector3d& h);

// ---- Vertical cylinder: radius r, z in [-half_height, half_height] ----

// sd = |max(w, 0)| + min(max(w_0, w_1), 0), w = (|p_xy| - r, |p_z| - half_height).
inline double cylinder_signed_distance(const Vector3d& p, double r, double half_height) {
  const double w0 = std::sqrt(p.x() * p.x() + p.y() * p.y()) - r;
  const double w1 = std::abs(p.z()) - half_height;
  const double o0 = std::max(w0, 0.0), o1 = std::max(w1, 0.0);
  return std::sqrt(o0 * o0 + o1 * o1) + std::min(std::max(w0, w1), 0.0);
}

inline Vector3d cylinder_closest_point(const Vector3d& p, double r, double half_height) {
  Vector3d q = p;
  const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
  if (rho > r) {
    q.x() *= r / rho;
    q.y() *= r / rho;
  }
  q.z() = std::clamp(p.z(), -half_height, half_height);
  return q;
}

// Roots t1 <= t2 of a t^2 + 2 b t + c = 0 (a > 0) in the cancellation-free form
// q = -(b + sign(b) sqrt(b^2 - a c)), roots q / a and c / q. False when none.
inline bool quadratic_roots(double a, double b, double c, double& t1, double& t2) {
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0) return false;
  const double q = b >= 0.0 ? -(b + std::sqrt(discriminant)) : -b + std::sqrt(discriminant);
  if (q == 0.0) {
    t1 = t2 = 0.0;
    return true;
  }
  t1 = q / a;
  t2 = c / q;
  if (t1 > t2) std::swap(t1, t2);
  return true;
}

// Side: |o_xy + t d_xy|^2 = r^2; caps: the slab |z| <= half_height; the solid's
// interval is their intersection.
inline bool cylinder_ray_interval(const Vector3d& o, const Vector3d& d, double r,
                                  double half_height, double& t_in, double& t_out) {
  double lo = -kInfinity, hi = kInfinity;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a == 0.0) {
    if (c > 0.0) return false;
  } else if (!quadratic_roots(a, o.x() * d.x() + o.y() * d.y(), c, lo, hi)) {
    return false;
  }
  if (d.z() == 0.0) {
    if (std::abs(o.z()) > half_height) return false;
  } else {
    double t1 = (-half_height - o.z()) / d.z();
    double t2 = (half_height - o.z()) / d.z();
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
  }
  if (lo > hi) return false;
  t_in = lo;
  t_out = hi;
  return true;
}

// Exact for a vertical segment and for a segment within the cap slab that stays
// outside the radius; otherwise golden-section search on the convex g (to 1e-13 in t).
SegmentMinimum cylinder_segment_minimum(const Vector3d& a, const Vector3d& b, double r,
                                        double half_height);

// ---- Sphere of radius r ----

inline double sphere_signed_distance(const Vector3d& p, double r) { return p.norm() - r; }

inline Vector3d sphere_closest_point(const Vector3d& p, double r) {
  const double n = p.norm();
  return n > r ? Vector3d(p * (r / n)) : p;
}

// |o + t d|^2 = r^2.
inline bool sphere_ray_interval(const Vector3d& o, const Vector3d& d, double r, double& t_in,
                                double& t_out) {
  return quadratic_roots(d.squaredNorm(), o.dot(d), o.squaredNorm() - r * r, t_in, t_out);
}

// min_t |a + t u| - r: the point of the segment nearest the centre.
inline SegmentMinimum sphere_segment_minimum(const Vector3d& a, const Vector3d& b, double r) {
  const Vector3d u = b - a;
  const double uu = u.squaredNorm();
  const double t = uu > 0.0 ? std::clamp(-a.dot(u) / uu, 0.0, 1.0) : 0.0;
  return {(a + t * u).norm() - r, t};
}

// ---- Helpers ----

// First contact of a ray with a solid whose line interval is [t_in, t_out]: t_in when
// ahead, 0 when the origin is inside, none (false) when the solid is behind.
inline bool first_hit(double t_in, double t_out, double& t) {
  if (t_out < 0.0) return false;
  t = std::max(t_in, 0.0);
  return true;
}

// Signed distance to an axis-aligned box given by its corners (lo, hi).
inline double corner_box_signed_distance(const Vector3d& p, const Vector3d& lo,
                                         const Vector3d& hi) {
  const Vector3d q = (lo - p).cwiseMax(p - hi);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace autotrans::scenario::geometry
