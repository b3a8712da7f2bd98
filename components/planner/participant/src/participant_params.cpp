#include "autotrans/planner/participant_params.hpp"

#include <cmath>
#include <stdexcept>

#include "autotrans/runtime/params.hpp"

namespace autotrans::planner {
namespace {

constexpr double kBig = 1e6;
const char* const kAxes[3] = {"x", "y", "z"};

void require(bool ok, const char* field, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("ParticipantParams.") + field + " must be " + rule);
}

}  // namespace

void ParticipantParams::validate() const {
  require(std::isfinite(drift_threshold) && drift_threshold > 0.0, "drift_threshold", "finite and > 0");
  require(std::isfinite(state_max_age_s) && state_max_age_s > 0.0, "state_max_age_s", "finite and > 0");
  require(std::isfinite(tracking_status_max_age_s) && tracking_status_max_age_s > 0.0, "tracking_status_max_age_s",
          "finite and > 0");
  require(std::isfinite(replan_period) && replan_period > 0.0, "replan_period", "finite and > 0");
  require(std::isfinite(look_ahead) && look_ahead >= 0.0, "look_ahead", "finite and >= 0");
  require(std::isfinite(collision_clearance), "collision_clearance", "finite");
  require(std::isfinite(goal_clearance) && goal_clearance >= 0.0, "goal_clearance", "finite and >= 0");
  require(bounds_min.allFinite() && bounds_max.allFinite(), "bounds_min", "finite (and bounds_max too)");
  require((bounds_min.array() < bounds_max.array()).all(), "bounds_min", "below bounds_max on every axis");
  require(std::isfinite(map_margin) && map_margin > 0.0, "map_margin", "finite and > 0");
  require(std::isfinite(map_clearance) && map_clearance >= 0.0, "map_clearance", "finite and >= 0");
  require(std::isfinite(goal_memory_s) && goal_memory_s >= 0.0, "goal_memory_s", "finite and >= 0");
}

runtime::ParamSchema ParticipantParams::schema() {
  const ParticipantParams d;
  runtime::ParamSchema s;
  s.number("drift_threshold", d.drift_threshold, 1e-3, kBig, "replan when the payload is this far from the reference, m")
      .number("state_max_age_s", d.state_max_age_s, 1e-3, 60.0,
              "a state older than this is not planned from (a first plan waits, a replan starts from the reference), s")
      .number("tracking_status_max_age_s", d.tracking_status_max_age_s, 1e-3, 60.0,
              "the NMPC's tracking_status is acted upon (replan past its bound) while at most this old, s")
      .number("replan_period", d.replan_period, 1e-3, 60.0, "period of the goal, map and drift checks, s")
      .number("look_ahead", d.look_ahead, 0.0, 10.0, "the new trajectory starts this long after a replan begins, s")
      .number("search_time_budget_ms", d.search_time_budget_ms, 0.0, 1e7,
              "wall-clock budget of a replan's seed search in real time, ms (0: none; lockstep: none)")
      .number("braking_deceleration", d.braking_deceleration, 0.1, 20.0,
              "a failed replan in front of a solid stops the vehicle at this deceleration, m/s^2")
      .number("retry_period", d.retry_period, 0.01, 60.0, "then plans again this often, s")
      .number("collision_clearance", d.collision_clearance, -1.0, 10.0,
              "replan when the remaining trajectory's surface clearance in the map is below this, m")
      .number("goal_clearance", d.goal_clearance, 0.0, 10.0,
              "reject a goal whose hanging system has less surface clearance, m")
      .number("map_margin", d.map_margin, 1e-3, kBig,
              "without --scenario the ESDF covers vehicle, goal and trajectory grown by this, m")
      .number("map_clearance", d.map_clearance, 0.0, 10.0,
              "without --scenario a plan keeps this whole-body clearance in the ESDF, m")
      .number("goal_memory_s", d.goal_memory_s, 0.0, 86400.0,
              "a restarted planner takes up its accepted goal if at most this old, s (0: forget)")
      .text("goal_file", d.goal_file, {}, "where the accepted goal is kept (empty: /tmp/autotrans-goal-<domain>-<vehicle>)");
  for (int k = 0; k < 3; ++k) {
    s.number(std::string("bounds.min.") + kAxes[k], d.bounds_min[k], -kBig, kBig,
             "planning region without --scenario, lowest corner, m");
    s.number(std::string("bounds.max.") + kAxes[k], d.bounds_max[k], -kBig, kBig,
             "planning region without --scenario, highest corner, m");
  }
  return s;
}

ParticipantParams ParticipantParams::from_file(const std::string& yaml_path, const std::vector<std::string>& overrides) {
  runtime::Params values(schema());
  values.load_file(yaml_path);
  for (const std::string& assignment : overrides) values.set_from_string(assignment, "--set");
  ParticipantParams out;
  out.drift_threshold = values.number("drift_threshold");
  out.state_max_age_s = values.number("state_max_age_s");
  out.tracking_status_max_age_s = values.number("tracking_status_max_age_s");
  out.replan_period = values.number("replan_period");
  out.look_ahead = values.number("look_ahead");
  out.search_time_budget_ms = values.number("search_time_budget_ms");
  out.braking_deceleration = values.number("braking_deceleration");
  out.retry_period = values.number("retry_period");
  out.collision_clearance = values.number("collision_clearance");
  out.goal_clearance = values.number("goal_clearance");
  out.map_margin = values.number("map_margin");
  out.map_clearance = values.number("map_clearance");
  out.goal_memory_s = values.number("goal_memory_s");
  out.goal_file = values.text("goal_file");
  for (int k = 0; k < 3; ++k) {
    out.bounds_min[k] = values.number(std::string("bounds.min.") + kAxes[k]);
    out.bounds_max[k] = values.number(std::string("bounds.max.") + kAxes[k]);
  }
  try {
    out.validate();
  } catch (const std::invalid_argument& error) {
    throw runtime::ConfigError(yaml_path, 0, "bounds", error.what());
  }
  return out;
}

}  // namespace autotrans::planner
