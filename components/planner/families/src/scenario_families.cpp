#include "autotrans/planner/scenario_families.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "autotrans/scenario/world.hpp"

namespace autotrans::planner {

namespace {

using Eigen::Vector3d;

constexpr double kHeight = 4.0;      // m, ceiling of every family
constexpr double kHalfWidth = 4.0;   // m, the volume spans y in [-4, 4]
constexpr double kCruise = 1.3;      // m, payload height at start and goal

// The hanging system at rest keeps `clearance` from every solid.
bool rest_is_clear(const scenario::World& world, const Vector3d& payload, const FamilyOptions& options) {
  const double clearance = options.clearance;
  const vehicle::Vehicle& v = options.vehicle;
  const Vector3d quadrotor = payload + Vector3d(0, 0, v.cable_length);
  return world.signed_distance(payload) >= v.payload_radius + clearance &&
         world.signed_distance(quadrotor) >= v.quad_radius + clearance &&
         world.segment_clearance(payload, quadrotor) >= clearance;
}

scenario::Scenario empty_volume(ScenarioFamily family, std::uint64_t seed, int index, const FamilyOptions& options) {
  scenario::Scenario s;
  s.name = std::string(family_name(family)) + "-" + std::to_string(seed) + "-" + std::to_string(index);
  s.seed = seed;
  s.bounds = {Vector3d(-1.0, -kHalfWidth, 0.0), Vector3d(options.length + 1.0, kHalfWidth, kHeight)};
  s.start = {Vector3d(0.0, 0.0, kCruise), 0.0};
  s.goal = {Vector3d(options.length, 0.0, kCruise), 0.0};
  return s;
}

void add_squares(scenario::Scenario& s, std::mt19937_64& rng, const FamilyOptions& options) {
  std::uniform_real_distribution<double> x(1.5, options.length - 1.5), y(-kHalfWidth + 0.5, kHalfWidth - 0.5),
      z(0.4, kHeight - 0.4), side(0.6, 1.4);
  for (int k = 0; k < options.square_count; ++k) {
    const Vector3d centre(x(rng), y(rng), z(rng));
    const Vector3d half = Vector3d::Constant(0.5 * side(rng));
    s.obstacles.push_back(scenario::AxisAlignedBox{centre - half, centre + half});
  }
}

void add_gap_wall(scenario::Scenario& s, std::mt19937_64& rng, const FamilyOptions& options) {
  constexpr double kThickness = 0.15;
  std::uniform_real_distribution<double> slot_height(0.70, 0.90), slot_width(1.4, 2.2), slot_y(-1.5, 1.5),
      slot_bottom(0.6, 1.6);
  const double wall_x = 0.5 * options.length, h = slot_height(rng), w = slot_width(rng), yc = slot_y(rng);
  const double z0 = slot_bottom(rng), z1 = z0 + h;
  const double x0 = wall_x - 0.5 * kThickness, x1 = wall_x + 0.5 * kThickness;
  // Below, above, left and right of the slot.
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(x0, -kHalfWidth, 0.0), Vector3d(x1, kHalfWidth, z0)});
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(x0, -kHalfWidth, z1), Vector3d(x1, kHalfWidth, kHeight)});
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(x0, -kHalfWidth, z0), Vector3d(x1, yc - 0.5 * w, z1)});
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(x0, yc + 0.5 * w, z0), Vector3d(x1, kHalfWidth, z1)});
  s.limits.a_max = 10.0;
}

// A wall of `thickness` across the whole volume, centred on x = wall_x and turned by
// `yaw_deg` about the vertical through (wall_x, 0), with one window: `window_width` wide
// about wall-frame y = window_y, from z0 to z1. The wall spans y in [-span, span] in its own
// frame, enough to close the volume at any turn used here.
void add_window_wall(scenario::Scenario& s, double wall_x, double yaw_deg, double thickness, double window_y,
                     double window_width, double z0, double z1) {
  const double span = 2.0 * kHalfWidth, top = s.bounds.max.z();
  const double left = window_y - 0.5 * window_width, right = window_y + 0.5 * window_width;
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  // Pieces as (wall-frame y range, z range).
  const double pieces[4][4] = {{-span, span, 0.0, z0}, {-span, span, z1, top}, {-span, left, z0, z1}, {right, span, z0, z1}};
  for (const auto& piece : pieces) {
    if (piece[1] <= piece[0] || piece[3] <= piece[2]) continue;
    const double yc = 0.5 * (piece[0] + piece[1]), zc = 0.5 * (piece[2] + piece[3]);
    const Vector3d size(thickness, piece[1] - piece[0], piece[3] - piece[2]);
    const Vector3d centre(wall_x - std::sin(yaw) * yc, std::cos(yaw) * yc, zc);
    if (yaw_deg == 0.0) {
      s.obstacles.push_back(scenario::AxisAlignedBox{centre - 0.5 * size, centre + 0.5 * size});
    } else {
      s.obstacles.push_back(scenario::TurnedBox{centre, size, yaw_deg});
    }
  }
}

// The widened gap families (issue 18). Each scene has one wall, or two in a row; windows
// in the middle heights, near the floor or near the ceiling; some walls turned.
// `held_out` selects the held-out ranges (wider in every quantity; never used for tuning).
void add_window_walls(scenario::Scenario& s, std::mt19937_64& rng, const FamilyOptions& options, bool held_out) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double t_lo = held_out ? 0.15 : 0.2, t_hi = held_out ? 0.45 : 0.4;
  const double w_lo = held_out ? 0.65 : 0.7, w_hi = held_out ? 1.3 : 1.2;
  const double h_lo = held_out ? 0.78 : 0.75, h_hi = held_out ? 1.05 : 1.0;
  const double turn = held_out ? 40.0 : 30.0;
  const int walls = unit(rng) < (held_out ? 0.3 : 0.25) ? 2 : 1;
  const double kind = unit(rng);  // where the windows are: middle, near the floor, near the ceiling
  const double length = options.length;
  for (int k = 0; k < walls; ++k) {
    const double wall_x = walls == 1 ? in(0.4, 0.6) * length : (k == 0 ? in(0.3, 0.4) : in(0.6, 0.7)) * length;
    const double thickness = in(t_lo, t_hi), width = in(w_lo, w_hi), height = in(h_lo, h_hi);
    double z0;
    if (kind < 0.6) {
      z0 = held_out ? in(0.6, 1.8) : in(0.75, 1.5);
    } else if (kind < 0.8) {
      z0 = held_out ? in(0.05, 0.4) : in(0.1, 0.4);  // near the floor
    } else {
      z0 = kHeight - height - (held_out ? in(0.05, 0.4) : in(0.1, 0.4));  // near the ceiling
    }
    const double yaw = unit(rng) < (held_out ? 0.35 : 0.3) ? in(-turn, turn) : 0.0;
    add_window_wall(s, wall_x, yaw, thickness, in(-1.5, 1.5), width, z0, z0 + height);
  }
  // Start and goal off the windows' axis, at cruise heights.
  s.start.payload = Vector3d(0.0, in(-2.5, 2.5), in(0.8, 2.0));
  s.goal.payload = Vector3d(length, in(-2.5, 2.5), in(0.8, 2.0));
  s.limits.a_max = 10.0;
}

void add_clutter(scenario::Scenario& s, std::mt19937_64& rng, const FamilyOptions& options) {
  const double area = (options.length - 3.0) * 2.0 * kHalfWidth;
  const int trunks = static_cast<int>(std::lround(options.clutter_density * area));
  std::uniform_real_distribution<double> x(1.5, options.length - 1.5), y(-kHalfWidth + 0.3, kHalfWidth - 0.3),
      radius(0.1, 0.3), unit(0.0, 1.0);
  for (int k = 0; k < trunks; ++k) {
    s.obstacles.push_back(scenario::Cylinder{Eigen::Vector2d(x(rng), y(rng)), radius(rng), 0.0, kHeight});
  }
  // A few low boxes (bushes) and hanging ones (branches).
  for (int k = 0; k < trunks / 6; ++k) {
    const Vector3d centre(x(rng), y(rng), unit(rng) < 0.5 ? 0.3 : kHeight - 0.4);
    const Vector3d half(0.2 + 0.3 * unit(rng), 0.2 + 0.3 * unit(rng), 0.3 + 0.2 * unit(rng));
    s.obstacles.push_back(scenario::TurnedBox{centre, 2.0 * half, 180.0 * unit(rng)});
  }
}

void add_floating(scenario::Scenario& s, std::mt19937_64& rng, const FamilyOptions& options) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double half_width = 1.5 + 2.5 * unit(rng), height = 2.2 + 1.8 * unit(rng);
  s.bounds = {Vector3d(-1.0, -half_width, 0.0), Vector3d(options.length + 1.0, half_width, height)};
  std::uniform_real_distribution<double> x(0.0, options.length), y(-half_width, half_width), z(0.0, height);
  const int count = static_cast<int>(std::lround(options.floating_density * options.length * 2.0 * half_width * height));
  for (int k = 0; k < count; ++k) {
    const double kind = unit(rng);
    if (kind < 0.5) {
      const Vector3d centre(x(rng), y(rng), z(rng));
      const Vector3d half = 0.5 * Vector3d(0.2 + 1.3 * unit(rng), 0.2 + 1.3 * unit(rng), 0.2 + 1.3 * unit(rng));
      s.obstacles.push_back(scenario::AxisAlignedBox{centre - half, centre + half});
    } else if (kind < 0.8) {
      s.obstacles.push_back(scenario::Cylinder{Eigen::Vector2d(x(rng), y(rng)), 0.1 + 0.3 * unit(rng), 0.0, height});
    } else {
      s.obstacles.push_back(scenario::Sphere{Vector3d(x(rng), y(rng), 0.3 + (height - 0.3) * unit(rng)),
                                             0.2 + 0.6 * unit(rng)});
    }
  }
  std::uniform_real_distribution<double> side(-half_width + 0.7, half_width - 0.7), cruise(0.5, height - 1.2);
  s.start.payload = Vector3d(0.0, side(rng), cruise(rng));
  s.goal.payload = Vector3d(options.length, side(rng), cruise(rng));
}

}  // namespace

const char* family_name(ScenarioFamily family) {
  switch (family) {
    case ScenarioFamily::kSquares:
      return "squares";
    case ScenarioFamily::kGap:
      return "gap";
    case ScenarioFamily::kClutter:
      return "clutter";
    case ScenarioFamily::kFloating:
      return "floating";
    case ScenarioFamily::kGapWide:
      return "gap_wide";
    case ScenarioFamily::kGapHeldOut:
      return "gap_heldout";
  }
  return "?";
}

ScenarioFamily family_from_name(const std::string& name) {
  if (name == "squares") return ScenarioFamily::kSquares;
  if (name == "gap") return ScenarioFamily::kGap;
  if (name == "clutter") return ScenarioFamily::kClutter;
  if (name == "floating") return ScenarioFamily::kFloating;
  if (name == "gap_wide") return ScenarioFamily::kGapWide;
  if (name == "gap_heldout") return ScenarioFamily::kGapHeldOut;
  throw std::invalid_argument("unknown scenario family '" + name +
                              "' (squares, gap, clutter, floating, gap_wide, gap_heldout)");
}

scenario::Scenario generate_scenario(ScenarioFamily family, std::uint64_t seed, int index,
                                     const FamilyOptions& options) {
  if (!(options.length >= 6.0)) throw std::invalid_argument("FamilyOptions.length must be at least 6 m");
  // One stream per (seed, index); redraw until start and goal are clear (the
  // attempt number is part of the stream, so the result stays deterministic).
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::seed_seq sequence{seed, static_cast<std::uint64_t>(index), static_cast<std::uint64_t>(family),
                           static_cast<std::uint64_t>(attempt)};
    std::mt19937_64 rng(sequence);
    scenario::Scenario s = empty_volume(family, seed, index, options);
    switch (family) {
      case ScenarioFamily::kSquares:
        add_squares(s, rng, options);
        break;
      case ScenarioFamily::kGap:
        add_gap_wall(s, rng, options);
        break;
      case ScenarioFamily::kClutter:
        add_clutter(s, rng, options);
        break;
      case ScenarioFamily::kFloating:
        add_floating(s, rng, options);
        break;
      case ScenarioFamily::kGapWide:
        add_window_walls(s, rng, options, false);
        break;
      case ScenarioFamily::kGapHeldOut:
        add_window_walls(s, rng, options, true);
        break;
    }
    scenario::validate_scenario(s);
    const scenario::World world(s);
    if (rest_is_clear(world, s.start.payload, options) && rest_is_clear(world, s.goal.payload, options)) {
      return s;
    }
  }
  throw std::runtime_error("generate_scenario: no clear start and goal after 1000 attempts");
}

}  // namespace autotrans::planner
