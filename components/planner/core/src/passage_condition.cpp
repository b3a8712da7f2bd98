// The passage condition (passage_condition.hpp): lean bound, walls and windows of the
// scenario's boxes, and the verdict.
#include "autotrans/planner/passage_condition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <variant>

namespace autotrans::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAngleTolerance = 1e-9;  // rad, normals equal mod pi
constexpr double kSlabTolerance = 1e-6;   // m, slab faces equal
// Cross-section coordinates closer than this are one grid line: abutting boxes whose
// shared edge differs by rounding (turned boxes) leave no sliver "window" between them.
constexpr double kSnap = 1e-9;  // m
// A window this much short of the need still counts as meeting it (rounding of the
// need's own arithmetic must not make a wall impassable).
constexpr double kMeetSlack = 1e-9;  // m

// One horizontal axis of one box as a candidate wall normal.
struct Candidate {
  int obstacle;
  double alpha;         // rad, normal direction, in [-kAngleTolerance, pi - kAngleTolerance)
  double lo, hi;        // slab along n, m
  double t0, t1;        // extent along t, m
  double z0, z1;        // extent along z, m
};

// n for a normalised angle; the quarter turns exactly, so axis-aligned walls give exact
// coordinates.
Eigen::Vector2d unit(double alpha) {
  if (std::abs(alpha) <= 1e-12) return {1.0, 0.0};
  if (std::abs(alpha - 0.5 * kPi) <= 1e-12) return {0.0, 1.0};
  return {std::cos(alpha), std::sin(alpha)};
}

Eigen::Vector2d along(const Eigen::Vector2d& n) { return {-n.y(), n.x()}; }

double normalised(double alpha) {
  alpha = std::fmod(alpha, kPi);
  if (alpha < 0.0) alpha += kPi;
  if (alpha >= kPi - kAngleTolerance) alpha -= kPi;  // about pi is about 0 (n flipped)
  return alpha;
}

// Both horizontal axes of a box with centre c, half sizes h (own axes) and yaw psi.
void add_candidates(int obstacle, const Eigen::Vector2d& c, const Eigen::Vector2d& h, double psi, double z0,
                    double z1, std::vector<Candidate>& out) {
  for (int axis = 0; axis < 2; ++axis) {
    const double alpha = normalised(psi + axis * 0.5 * kPi);
    const Eigen::Vector2d n = unit(alpha), t = along(n);
    const double h_n = axis == 0 ? h.x() : h.y(), h_t = axis == 0 ? h.y() : h.x();
    const double s = n.dot(c), u = t.dot(c);
    out.push_back({obstacle, alpha, s - h_n, s + h_n, u - h_t, u + h_t, z0, z1});
  }
}

std::vector<Candidate> candidates(const scenario::Scenario& scenario) {
  std::vector<Candidate> out;
  for (int i = 0; i < static_cast<int>(scenario.obstacles.size()); ++i) {
    const scenario::Obstacle& obstacle = scenario.obstacles[static_cast<size_t>(i)];
    if (const auto* box = std::get_if<scenario::AxisAlignedBox>(&obstacle)) {
      const Eigen::Vector3d c = 0.5 * (box->min + box->max), h = 0.5 * (box->max - box->min);
      add_candidates(i, c.head<2>(), h.head<2>(), 0.0, box->min.z(), box->max.z(), out);
    } else if (const auto* turned = std::get_if<scenario::TurnedBox>(&obstacle)) {
      const Eigen::Vector3d h = 0.5 * turned->size;
      add_candidates(i, turned->center.head<2>(), h.head<2>(), turned->yaw_deg * kPi / 180.0,
                     turned->center.z() - h.z(), turned->center.z() + h.z(), out);
    }
  }
  return out;
}

// The t range of the bounds rectangle inside the strip lo <= n.p <= hi: the extremes of
// a convex polygon are at its vertices, i.e. the rectangle's corners inside the strip and
// the strip lines' crossings of the rectangle's edges. False when they do not meet.
bool strip_extent(const scenario::Bounds& bounds, const Eigen::Vector2d& n, double lo, double hi, double& t_min,
                  double& t_max) {
  const Eigen::Vector2d t = along(n);
  const Eigen::Vector2d corners[4] = {{bounds.min.x(), bounds.min.y()},
                                      {bounds.max.x(), bounds.min.y()},
                                      {bounds.max.x(), bounds.max.y()},
                                      {bounds.min.x(), bounds.max.y()}};
  t_min = std::numeric_limits<double>::infinity();
  t_max = -t_min;
  const auto take = [&](const Eigen::Vector2d& p) {
    t_min = std::min(t_min, t.dot(p));
    t_max = std::max(t_max, t.dot(p));
  };
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& p = corners[k];
    const Eigen::Vector2d& q = corners[(k + 1) % 4];
    const double sp = n.dot(p), sq = n.dot(q);
    if (sp >= lo && sp <= hi) take(p);
    if (sp == sq) continue;
    for (const double level : {lo, hi}) {
      const double u = (level - sp) / (sq - sp);
      if (u >= 0.0 && u <= 1.0) take(p + u * (q - p));
    }
  }
  return t_min <= t_max;
}

// Sorted grid lines with values within kSnap merged into the first of their run.
std::vector<double> grid_lines(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::vector<double> lines;
  for (const double v : values) {
    if (lines.empty() || v - lines.back() > kSnap) lines.push_back(v);
  }
  return lines;
}

// Index of the grid line a value was merged into (see grid_lines).
int line_index(const std::vector<double>& lines, double v) {
  return static_cast<int>(std::upper_bound(lines.begin(), lines.end(), v + kSnap) - lines.begin()) - 1;
}

struct Rect {
  double t0, t1, z0, z1;
};

// The uncovered region of [t_min, t_max] x [z_min, z_max] minus the rectangles:
// coordinate compression, coverage by a 2D difference array, 4-connected components.
std::vector<WallWindow> windows_of(const std::vector<Rect>& rects, double t_min, double t_max, double z_min,
                                   double z_max) {
  std::vector<double> ts{t_min, t_max}, zs{z_min, z_max};
  for (const Rect& r : rects) {
    ts.insert(ts.end(), {r.t0, r.t1});
    zs.insert(zs.end(), {r.z0, r.z1});
  }
  const std::vector<double> tl = grid_lines(std::move(ts)), zl = grid_lines(std::move(zs));
  const int nt = static_cast<int>(tl.size()) - 1, nz = static_cast<int>(zl.size()) - 1;
  if (nt <= 0 || nz <= 0) return {};
  // Difference array over (nt + 1) x (nz + 1) corners, then prefix sums: cover counts.
  std::vector<int> cover(static_cast<size_t>((nt + 1) * (nz + 1)), 0);
  const auto at = [&](int i, int j) -> int& { return cover[static_cast<size_t>(i * (nz + 1) + j)]; };
  for (const Rect& r : rects) {
    const int i0 = line_index(tl, r.t0), i1 = line_index(tl, r.t1);
    const int j0 = line_index(zl, r.z0), j1 = line_index(zl, r.z1);
    if (i0 >= i1 || j0 >= j1) continue;  // thinner than kSnap
    ++at(i0, j0);
    --at(i1, j0);
    --at(i0, j1);
    ++at(i1, j1);
  }
  for (int i = 0; i <= nt; ++i) {
    for (int j = 0; j <= nz; ++j) {
      if (i > 0) at(i, j) += at(i - 1, j);
      if (j > 0) at(i, j) += at(i, j - 1);
      if (i > 0 && j > 0) at(i, j) -= at(i - 1, j - 1);
    }
  }
  std::vector<char> seen(static_cast<size_t>(nt * nz), 0);
  const auto free_cell = [&](int i, int j) { return at(i, j) == 0; };
  std::vector<WallWindow> out;
  std::vector<std::pair<int, int>> stack;
  for (int i = 0; i < nt; ++i) {
    for (int j = 0; j < nz; ++j) {
      if (!free_cell(i, j) || seen[static_cast<size_t>(i * nz + j)]) continue;
      int i_lo = i, i_hi = i, j_lo = j, j_hi = j;
      seen[static_cast<size_t>(i * nz + j)] = 1;
      stack.assign(1, {i, j});
      while (!stack.empty()) {
        const auto [ci, cj] = stack.back();
        stack.pop_back();
        i_lo = std::min(i_lo, ci), i_hi = std::max(i_hi, ci);
        j_lo = std::min(j_lo, cj), j_hi = std::max(j_hi, cj);
        const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int ni = ci + di[k], nj = cj + dj[k];
          if (ni < 0 || nj < 0 || ni >= nt || nj >= nz) continue;
          char& mark = seen[static_cast<size_t>(ni * nz + nj)];
          if (mark || !free_cell(ni, nj)) continue;
          mark = 1;
          stack.push_back({ni, nj});
        }
      }
      WallWindow w;
      w.t_min = tl[static_cast<size_t>(i_lo)];
      w.t_max = tl[static_cast<size_t>(i_hi + 1)];
      w.z_min = zl[static_cast<size_t>(j_lo)];
      w.z_max = zl[static_cast<size_t>(j_hi + 1)];
      w.width = w.t_max - w.t_min;
      w.height = w.z_max - w.z_min;
      out.push_back(w);
    }
  }
  return out;
}

}  // namespace

double largest_cable_lean(double a_max, double taut_margin, double gravity) {
  if (!std::isfinite(a_max) || !std::isfinite(taut_margin) || !std::isfinite(gravity) || a_max < 0.0 ||
      taut_margin <= 0.0 || gravity <= 0.0) {
    throw std::invalid_argument("largest_cable_lean: need finite a_max >= 0, taut_margin > 0, gravity > 0");
  }
  const double A = a_max, g = gravity, tau = taut_margin;
  if (tau > g + A) throw std::invalid_argument("largest_cable_lean: no taut acceleration within a_max");
  if (A < g && (g * g - A * A) / g >= tau) return std::asin(A / g);  // tangent circle in the set
  const double rim = std::sqrt(std::max(0.0, A * A - (g - tau) * (g - tau)));  // cut circle binds
  return std::atan2(rim, tau);
}

PassageNeed passage_need(double thickness, double lean, double cable_length, double payload_radius,
                         double quadrotor_radius) {
  const double d = thickness, l = cable_length;
  const double r_small = std::min(payload_radius, quadrotor_radius);
  const double r_large = std::max(payload_radius, quadrotor_radius);
  PassageNeed need;
  // Part of the cable outside the slab when it leaves the far face: only the leading
  // sphere is pinned; otherwise the whole cable and both spheres are inside.
  need.height = l * std::sin(lean) > d ? d / std::tan(lean) + r_small
                                       : l * std::cos(lean) + payload_radius + quadrotor_radius;
  need.height = std::max(need.height, 2.0 * r_large);  // each sphere passes
  need.width = 2.0 * r_large;
  return need;
}

std::vector<Wall> find_walls(const scenario::Scenario& scenario, double start_margin, double goal_margin) {
  const std::vector<Candidate> all = candidates(scenario);
  // Group by (normal, slab); a handful of groups, so a linear scan is enough.
  std::vector<std::vector<const Candidate*>> groups;
  for (const Candidate& c : all) {
    auto match = std::find_if(groups.begin(), groups.end(), [&](const std::vector<const Candidate*>& group) {
      const Candidate& g = *group.front();
      return std::abs(c.alpha - g.alpha) <= kAngleTolerance && std::abs(c.lo - g.lo) <= kSlabTolerance &&
             std::abs(c.hi - g.hi) <= kSlabTolerance;
    });
    if (match == groups.end()) {
      groups.push_back({&c});
    } else {
      match->push_back(&c);
    }
  }

  const Eigen::Vector3d& start = scenario.start.payload;
  const Eigen::Vector3d& goal = scenario.goal.payload;
  const scenario::Bounds& bounds = scenario.bounds;
  std::vector<Wall> walls;
  for (const std::vector<const Candidate*>& group : groups) {
    const Candidate& first = *group.front();
    const Eigen::Vector2d n = unit(first.alpha), t = along(n);
    const double a = first.lo, b = first.hi;
    const double s_start = n.dot(start.head<2>()), s_goal = n.dot(goal.head<2>());
    const bool forward = s_start < a - start_margin && s_goal > b + goal_margin;
    const bool backward = s_start > b + start_margin && s_goal < a - goal_margin;
    if (!forward && !backward) continue;
    double t_min = 0.0, t_max = 0.0;
    if (!strip_extent(bounds, n, a, b, t_min, t_max)) continue;
    const double z_min = bounds.min.z(), z_max = bounds.max.z();

    Wall wall;
    wall.normal_deg = std::max(0.0, first.alpha) * 180.0 / kPi;
    wall.normal = Eigen::Vector3d(n.x(), n.y(), 0.0);
    wall.slab_min = a;
    wall.slab_max = b;
    wall.thickness = b - a;
    const double mid = 0.5 * (a + b);
    wall.crossing_fraction = (mid - s_start) / (s_goal - s_start);
    wall.crossing = start + wall.crossing_fraction * (goal - start);
    std::vector<Rect> rects;
    for (const Candidate* c : group) {
      wall.obstacles.push_back(c->obstacle);
      const Rect r{std::max(c->t0, t_min), std::min(c->t1, t_max), std::max(c->z0, z_min), std::min(c->z1, z_max)};
      if (r.t0 < r.t1 && r.z0 < r.z1) rects.push_back(r);
    }
    wall.windows = windows_of(rects, t_min, t_max, z_min, z_max);
    for (WallWindow& w : wall.windows) {
      const Eigen::Vector2d p = mid * n + 0.5 * (w.t_min + w.t_max) * t;
      w.centre = Eigen::Vector3d(p.x(), p.y(), 0.5 * (w.z_min + w.z_max));
    }
    walls.push_back(std::move(wall));
  }
  std::sort(walls.begin(), walls.end(),
            [](const Wall& x, const Wall& y) { return x.crossing_fraction < y.crossing_fraction; });
  return walls;
}

PassageVerdict check_passages(const scenario::Scenario& scenario, const CheckLimits& limits) {
  PassageVerdict verdict;
  const double g = limits.gravity, l = limits.cable_length;
  verdict.a_max = limits.a_max * (1.0 + limits.tolerance);
  verdict.taut_margin = limits.taut_margin * (1.0 - limits.tolerance);
  verdict.largest_lean_rad = largest_cable_lean(verdict.a_max, verdict.taut_margin, g);
  // The check accepts a start up to start_tolerance off with acceleration up to that
  // (lean up to asin(a / (g - a))), and an end goal_position_tolerance off with
  // acceleration up to goal_acceleration_tolerance: where the cable's ends may be.
  const auto lean_sine = [&](double acceleration) { return acceleration / std::max(g - acceleration, 1e-9); };
  const double start_margin = limits.start_tolerance + l * lean_sine(limits.start_tolerance);
  const double goal_margin = limits.goal_position_tolerance + l * lean_sine(limits.goal_acceleration_tolerance);
  verdict.walls = find_walls(scenario, start_margin, goal_margin);

  for (int k = 0; k < static_cast<int>(verdict.walls.size()); ++k) {
    Wall& wall = verdict.walls[static_cast<size_t>(k)];
    const PassageNeed need =
        passage_need(wall.thickness, verdict.largest_lean_rad, l, limits.payload_radius, limits.quadrotor_radius);
    wall.need_height = need.height;
    wall.need_width = need.width;
    wall.passable = false;
    double best = -1.0;
    for (int w = 0; w < static_cast<int>(wall.windows.size()); ++w) {
      const WallWindow& window = wall.windows[static_cast<size_t>(w)];
      const double score = std::min(window.height / need.height, window.width / need.width);
      if (score > best) best = score, wall.best_window = w;
      if (window.height >= need.height - kMeetSlack && window.width >= need.width - kMeetSlack) wall.passable = true;
    }
    if (wall.passable || verdict.impassable) continue;
    verdict.impassable = true;
    verdict.blocking_wall = k;
    verdict.need_height = need.height;
    verdict.need_width = need.width;
    char line[512];
    if (wall.windows.empty()) {
      std::snprintf(line, sizeof line,
                    "the wall at x = %.2f m, y = %.2f m (%.2f m thick) closes the volume: no opening",
                    wall.crossing.x(), wall.crossing.y(), wall.thickness);
    } else {
      const WallWindow& window = wall.windows[static_cast<size_t>(wall.best_window)];
      std::snprintf(line, sizeof line,
                    "the wall at x = %.2f m, y = %.2f m (%.2f m thick): its best window is %.2f m high and %.2f m "
                    "wide; at the largest lean the limits allow (%.1f deg from vertical: a_max %.2f m/s^2, taut "
                    "margin %.2f m/s^2) the hanging system needs %.2f m high and %.2f m wide",
                    wall.crossing.x(), wall.crossing.y(), wall.thickness, window.height, window.width,
                    verdict.largest_lean_rad * 180.0 / kPi, verdict.a_max, verdict.taut_margin, need.height,
                    need.width);
    }
    verdict.reason = line;
  }
  return verdict;
}

PassageVerdict check_passages(const scenario::Scenario& scenario, const vehicle::Vehicle& vehicle) {
  return check_passages(scenario, CheckLimits::for_vehicle(vehicle, scenario));
}

}  // namespace autotrans::planner
