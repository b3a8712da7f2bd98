// The crossing seed of the front end (see crossing_seed.hpp).
#include "autotrans/planner/crossing_seed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace autotrans::planner {
namespace {

const Eigen::Vector3d kHanging(0.0, 0.0, -1.0);  // rho at rest (quadrotor to payload)

void require(bool condition, const char* field, const char* rule) {
  if (!condition) throw std::invalid_argument(std::string("CrossingParams.") + field + ": " + rule);
}

// The guide's way from start: cell steps downhill in geodesic distance to the goal.
std::vector<Eigen::Vector3d> guide_way(const GeodesicGuide& guide, const Eigen::Vector3d& start,
                                       const CrossingParams& params) {
  std::vector<Eigen::Vector3d> way{start};
  double here = guide.distance(start);
  if (!std::isfinite(here)) return {};
  const double h = params.guide_resolution;
  for (int step = 0; step < params.max_way_steps && here > h; ++step) {
    Eigen::Vector3d best = way.back();
    double best_distance = here;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Eigen::Vector3d next = way.back() + h * Eigen::Vector3d(dx, dy, dz);
          const double distance = guide.distance(next);
          if (distance < best_distance) {
            best_distance = distance;
            best = next;
          }
        }
      }
    }
    if (!(best_distance < here)) break;  // a flat spot: the way ends here
    way.push_back(best);
    here = best_distance;
  }
  return way;
}

// The least acceleration magnitude range for a cable lean: w = s d, u = w - g e_z with
// |u| <= a_max and w_z >= epsilon (as KinodynamicAstarParams::lean_input_azimuths).
bool lean_magnitudes(const KinodynamicAstarParams& p, double lean, double& s_low, double& s_high) {
  const double g = p.gravity;
  const double reach = p.a_max * p.a_max - g * g * std::sin(lean) * std::sin(lean);
  if (reach < 0.0) return false;
  s_low = std::max(g * std::cos(lean) - std::sqrt(reach), p.tension_epsilon / std::cos(lean));
  s_high = (g * std::cos(lean) + std::sqrt(reach)) * (1.0 - 1e-9);
  return s_low <= s_high;
}

}  // namespace

void CrossingParams::validate() const {
  require(std::isfinite(guide_resolution) && guide_resolution > 0.0, "guide_resolution", "must be > 0 m");
  require(std::isfinite(probe_step) && probe_step > 0.0, "probe_step", "must be > 0 m");
  require(!heights.empty(), "heights", "must not be empty");
  require(!speeds.empty(), "speeds", "must not be empty");
  for (const double s : speeds) require(std::isfinite(s) && s > 0.0, "speeds", "must be > 0 m/s");
  require(!leans_deg.empty(), "leans_deg", "must not be empty");
  for (const double lean : leans_deg) require(lean > 0.0 && lean < 90.0, "leans_deg", "must be in (0, 90) degrees");
  require(std::isfinite(time_step) && time_step > 0.0, "time_step", "must be > 0 s");
  require(std::isfinite(max_half_duration) && max_half_duration >= time_step, "max_half_duration",
          "must be >= time_step");
  require(max_way_steps >= 1, "max_way_steps", "must be >= 1");
}

std::optional<Crossing> find_crossing(const KinodynamicAstar& search, const GeodesicGuide& guide,
                                      const Eigen::Vector3d& start, const DistanceField& field,
                                      const CrossingParams& params) {
  params.validate();
  const KinodynamicAstarParams& p = search.params();
  const WholeBodyBubbles& bubbles = search.bubbles();
  const auto upright = [&](const Eigen::Vector3d& payload) {
    return bubbles.clear(field, payload, kHanging, p.safety_margin);
  };
  const std::vector<Eigen::Vector3d> way = guide_way(guide, start, params);
  if (way.size() < 2) return std::nullopt;

  // The way sampled every probe_step; the first blocked run after a clear sample.
  std::vector<Eigen::Vector3d> probes;
  for (std::size_t i = 0; i + 1 < way.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((way[i + 1] - way[i]).norm() / params.probe_step)));
    for (int k = 0; k < n; ++k) probes.push_back(way[i] + (way[i + 1] - way[i]) * (static_cast<double>(k) / n));
  }
  probes.push_back(way.back());
  std::size_t first = 0;
  while (first < probes.size() && !upright(probes[first])) ++first;  // the start itself may be tight
  while (first < probes.size() && upright(probes[first])) ++first;
  if (first >= probes.size()) return std::nullopt;  // upright all the way
  std::size_t last = first;
  while (last + 1 < probes.size() && !upright(probes[last + 1])) ++last;
  if (last + 1 >= probes.size()) return std::nullopt;  // blocked up to the goal: not an opening
  Crossing crossing;
  crossing.opening = probes[(first + last) / 2];
  Eigen::Vector3d across = probes[last + 1] - probes[first - 1];
  across.z() = 0.0;
  if (across.norm() < 1e-6) return std::nullopt;  // a vertical shaft: not handled here
  crossing.direction = across.normalized();
  const Eigen::Vector3d& d = crossing.direction;
  const Eigen::Vector3d side(-d.y(), d.x(), 0.0);

  // The opening's lowest payload height and its middle across, at c.
  const double fit = p.payload_radius + p.safety_margin, scan = 0.02;
  const auto fits = [&](const Eigen::Vector3d& payload) { return field.distance(payload) >= fit; };
  Eigen::Vector3d centre = crossing.opening;
  if (!fits(centre)) return std::nullopt;
  double left = 0.0, right = 0.0;
  while (left < 3.0 && fits(centre + (left + scan) * side)) left += scan;
  while (right < 3.0 && fits(centre - (right + scan) * side)) right += scan;
  centre += 0.5 * (left - right) * side;
  double low = 0.0;
  while (low < 3.0 && fits(centre - (low + scan) * Eigen::Vector3d::UnitZ())) low += scan;
  const Eigen::Vector3d bottom = centre - low * Eigen::Vector3d::UnitZ();

  const double g = p.gravity;
  for (const double height : params.heights) {
    const Eigen::Vector3d c = bottom + height * Eigen::Vector3d::UnitZ();
    if (!fits(c)) continue;
    for (const double speed : params.speeds) {
      const Eigen::Vector3d velocity = std::min(speed, p.v_max) * d;
      for (const double ahead : {1.0, -1.0}) {
        for (const double lean_deg : params.leans_deg) {
          const double lean = lean_deg * std::numbers::pi / 180.0;
          double s_low = 0.0, s_high = 0.0;
          if (!lean_magnitudes(p, lean, s_low, s_high)) continue;
          for (const double s : {s_high, s_low}) {
            const Eigen::Vector3d w = s * (ahead * std::sin(lean) * d + std::cos(lean) * Eigen::Vector3d::UnitZ());
            const Eigen::Vector3d u = w - g * Eigen::Vector3d::UnitZ();
            // The least times back and ahead at which the system hangs clear again.
            const auto end_time = [&](double sign) {
              for (double t = params.time_step; t <= params.max_half_duration + 1e-12; t += params.time_step) {
                const Eigen::Vector3d end_velocity = velocity + sign * t * u;
                if (end_velocity.norm() > p.v_max) return -1.0;
                if (upright(c + sign * t * velocity + 0.5 * t * t * u)) return t;
              }
              return -1.0;
            };
            const double t_in = end_time(-1.0), t_out = end_time(1.0);
            if (t_in <= 0.0 || t_out <= 0.0) continue;
            ++crossing.candidates;
            const CubicSegment segment = CubicSegment::constant_acceleration(
                c - t_in * velocity + 0.5 * t_in * t_in * u, velocity - t_in * u, u, t_in + t_out);
            if (search.segment_is_feasible(segment, field)) {
              crossing.segment = segment;
              return crossing;
            }
          }
        }
      }
    }
  }
  return std::nullopt;
}

KinodynamicPath reversed_path(const KinodynamicPath& path) {
  KinodynamicPath out;
  out.cost = path.cost;
  for (auto it = path.segments.rbegin(); it != path.segments.rend(); ++it) {
    const double T = it->duration;
    CubicSegment back;
    // p'(t) = p(T - t): p'(0) = p(T), p'' (0) = p''(T), p''' = -p'''.
    back.start_position = it->position(T);
    back.start_velocity = -it->velocity(T);
    back.c2 = 0.5 * it->acceleration(T);
    back.c3 = -it->c3;
    back.duration = T;
    out.segments.push_back(back);
  }
  return out;
}

}  // namespace autotrans::planner
