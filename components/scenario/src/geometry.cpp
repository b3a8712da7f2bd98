#include "geometry.hpp"

namespace autotrans::scenario::geometry {

namespace {

// Golden-section search for the minimum of a convex g on [0, 1]. For convex g,
// g(x1) <= g(x2) (x1 < x2) leaves a minimiser in [lo, x2], so the bracket keeps one.
template <class G>
SegmentMinimum convex_minimum(const G& g) {
  constexpr double kRatio = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kRatio * (hi - lo), x2 = lo + kRatio * (hi - lo);
  double g1 = g(x1), g2 = g(x2);
  while (hi - lo > 1e-13) {
    if (g1 <= g2) {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = hi - kRatio * (hi - lo);
      g1 = g(x1);
    } else {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = lo + kRatio * (hi - lo);
      g2 = g(x2);
    }
  }
  SegmentMinimum best{g1, x1};
  if (g2 < best.clearance) best = {g2, x2};
  const double g0 = g(0.0), g_end = g(1.0);
  if (g0 < best.clearance) best = {g0, 0.0};
  if (g_end < best.clearance) best = {g_end, 1.0};
  return best;
}

}  // namespace

SegmentMinimum box_segment_minimum(const Vector3d& a, const Vector3d& b, const Vector3d& h) {
  const Vector3d u = b - a;

  // Clip the segment to the closed box.
  double t0 = 0.0, t1 = 1.0;
  bool meets = true;
  for (int i = 0; i < 3 && meets; ++i) {
    if (u[i] == 0.0) {
      meets = std::abs(a[i]) <= h[i];
      continue;
    }
    double ta = (-h[i] - a[i]) / u[i];
    double tb = (h[i] - a[i]) / u[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    meets = t0 <= t1;
  }

  if (meets) {
    // Inside: g(t) = max_k (c_k + m_k t) over the six faces.
    double slope[6], intercept[6];
    for (int i = 0; i < 3; ++i) {
      slope[2 * i] = u[i];
      intercept[2 * i] = a[i] - h[i];
      slope[2 * i + 1] = -u[i];
      intercept[2 * i + 1] = -a[i] - h[i];
    }
    const auto g = [&](double t) {
      double value = intercept[0] + slope[0] * t;
      for (int k = 1; k < 6; ++k) value = std::max(value, intercept[k] + slope[k] * t);
      return value;
    };
    SegmentMinimum best{g(t0), t0};
    const double g1 = g(t1);
    if (g1 < best.clearance) best = {g1, t1};
    for (int k = 0; k < 6; ++k) {
      for (int l = k + 1; l < 6; ++l) {
        const double dm = slope[k] - slope[l];
        if (dm == 0.0) continue;
        const double t = (intercept[l] - intercept[k]) / dm;
        if (!(t > t0 && t < t1)) continue;
        const double value = g(t);
        if (value < best.clearance) best = {value, t};
      }
    }
    best.clearance = std::min(best.clearance, 0.0);
    return best;
  }

  // Outside: breakpoints where a coordinate crosses a face plane.
  double breaks[8];
  int count = 0;
  breaks[count++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (u[i] == 0.0) continue;
    for (const double plane : {-h[i], h[i]}) {
      const double t = (plane - a[i]) / u[i];
      if (t > 0.0 && t < 1.0) breaks[count++] = t;
    }
  }
  breaks[count++] = 1.0;
  std::sort(breaks, breaks + count);

  SegmentMinimum best{kInfinity, 0.0};
  for (int k = 0; k + 1 < count; ++k) {
    const double ta = breaks[k], tb = breaks[k + 1];
    const double tm = 0.5 * (ta + tb);
    // On this piece g^2 = sum over axes outside of (alpha_i + beta_i t)^2.
    double sum_bb = 0.0, sum_ab = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = a[i] + tm * u[i];
      if (x > h[i]) {
        sum_bb += u[i] * u[i];
        sum_ab += (a[i] - h[i]) * u[i];
      } else if (x < -h[i]) {
        sum_bb += u[i] * u[i];
        sum_ab += (-h[i] - a[i]) * -u[i];
      }
    }
    const double t = sum_bb > 0.0 ? std::clamp(-sum_ab / sum_bb, ta, tb) : ta;
    const double value = box_signed_distance(a + t * u, h);
    if (value < best.clearance) best = {value, t};
  }
  return best;
}

SegmentMinimum cylinder_segment_minimum(const Vector3d& a, const Vector3d& b, double r,
                                        double half_height) {
  const Vector3d u = b - a;
  const auto g = [&](double t) { return cylinder_signed_distance(a + t * u, r, half_height); };

  if (u.x() == 0.0 && u.y() == 0.0) {
    // Vertical: sd grows with |z|, so the minimum is at the z nearest the mid-height.
    const double t = u.z() == 0.0 ? 0.0 : std::clamp(-a.z() / u.z(), 0.0, 1.0);
    return {g(t), t};
  }
  if (std::abs(a.z()) <= half_height && std::abs(b.z()) <= half_height) {
    // Within the cap slab the solid is a disc: nearest horizontal approach to the axis.
    const double uu = u.x() * u.x() + u.y() * u.y();
    const double t = std::clamp(-(a.x() * u.x() + a.y() * u.y()) / uu, 0.0, 1.0);
    const double rho = std::hypot(a.x() + t * u.x(), a.y() + t * u.y());
    if (rho >= r) return {rho - r, t};
  }
  return convex_minimum(g);
}

}  // namespace autotrans::scenario::geometry
