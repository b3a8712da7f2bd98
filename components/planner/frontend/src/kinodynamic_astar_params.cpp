// Parameter validation and status names of the kinodynamic A*.
#include <cmath>
#include <stdexcept>
#include <string>

#include "autotrans/planner/kinodynamic_astar.hpp"

namespace autotrans::planner {
namespace {

void require(bool condition, const char* field, const char* rule) {
  if (!condition) {
    throw std::invalid_argument(std::string("KinodynamicAstarParams.") + field + ": " + rule);
  }
}

bool positive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

void KinodynamicAstarParams::validate() const {
  require(positive(position_resolution), "position_resolution", "must be > 0 m");
  require(positive(velocity_resolution), "velocity_resolution", "must be > 0 m/s");
  require(positive(primitive_duration), "primitive_duration", "must be > 0 s");
  require(input_samples_per_axis >= 2, "input_samples_per_axis", "must be >= 2");
  require(positive(lambda_T), "lambda_T", "must be > 0 m^2/s^4");
  require(std::isfinite(guide_weight) && guide_weight >= 0.0, "guide_weight", "must be finite and >= 0");
  require(std::isfinite(heuristic_weight) && heuristic_weight >= 1.0, "heuristic_weight",
          "must be >= 1");
  require(max_expansions >= 1, "max_expansions", "must be >= 1");
  require(shot_interval >= 1, "shot_interval", "must be >= 1");
  require(shot_retries >= 0, "shot_retries", "must be >= 0");
  require(std::isfinite(shot_slowdown) && shot_slowdown > 1.0, "shot_slowdown", "must be > 1");
  require(positive(v_max), "v_max", "must be > 0 m/s");
  require(positive(a_max), "a_max", "must be > 0 m/s^2");
  require(positive(gravity), "gravity", "must be > 0 m/s^2");
  require(positive(tension_epsilon) && tension_epsilon < gravity, "tension_epsilon",
          "must be in (0, gravity) m/s^2");
  require(positive(cable_length), "cable_length", "must be > 0 m");
  require(positive(payload_radius), "payload_radius", "must be > 0 m");
  require(positive(quadrotor_radius), "quadrotor_radius", "must be > 0 m");
  require(positive(cable_bubble_radius), "cable_bubble_radius", "must be > 0 m");
  require(positive(safety_margin), "safety_margin", "must be > 0 m");
  // Between samples a clearance may drop by check_spacing / 2; the margin must absorb it.
  require(positive(check_spacing) && check_spacing < 2.0 * safety_margin, "check_spacing",
          "must be > 0 m and < 2 * safety_margin");
  require(lean_input_azimuths >= 0, "lean_input_azimuths", "must be >= 0");
  require(lean_input_steps >= 1, "lean_input_steps", "must be >= 1");
  require(std::isfinite(lean_input_max_deg) && lean_input_max_deg > 0.0 && lean_input_max_deg < 90.0,
          "lean_input_max_deg", "must be in (0, 90) degrees");
  require(bounds_min.allFinite(), "bounds_min", "must be finite");
  require(bounds_max.allFinite() && (bounds_max.array() > bounds_min.array()).all(), "bounds_max",
          "must be finite and > bounds_min on every axis");
}

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::kSuccess: return "success";
    case SearchStatus::kStartOutsideBounds: return "start outside bounds";
    case SearchStatus::kGoalOutsideBounds: return "goal outside bounds";
    case SearchStatus::kStartInfeasible: return "start speed above v_max";
    case SearchStatus::kStartInCollision: return "start in collision";
    case SearchStatus::kGoalInCollision: return "goal in collision";
    case SearchStatus::kNoPathFound: return "no path found";
  }
  return "unknown";
}

}  // namespace autotrans::planner
