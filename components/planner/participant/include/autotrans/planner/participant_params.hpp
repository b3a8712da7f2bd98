#pragma once
// Parameters of the autotrans-planner participant (config/planner_participant.yaml):
// when it replans and from where. The planning itself is set by config/planner.yaml
// (PlannerParams). Units: metres, seconds.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace autotrans::runtime {
class ParamSchema;
}

namespace autotrans::planner {

struct ParticipantParams {
  // m, > 0: replan when |payload - reference position| exceeds this.
  double drift_threshold = 0.5;
  // s, > 0: a state older than this is not planned from.
  double state_max_age_s = 0.5;
  // s, > 0: a tracking_status from the NMPC older than this is not acted upon.
  double tracking_status_max_age_s = 0.5;
  // s, > 0: period of the participant's work (goal, map and drift checks).
  double replan_period = 0.1;
  // s, >= 0: the new trajectory starts this long after the replan begins (the
  // planning time the controller keeps following the old one).
  double look_ahead = 0.3;
  // ms, >= 0: wall-clock budget of a replan's seed search when flying in real time
  // (PlannerParams::search_time_budget_ms; a lockstep flight uses expansion budgets only,
  // so that it repeats). A replan that finds no path says so within it; 0: no budget.
  double search_time_budget_ms = 80.0;
  // When a replan fails while the trajectory being flown runs into a solid, the planner
  // publishes a stop (braking_trajectory) at this deceleration, m/s^2 (> 0), and plans
  // again every retry_period s (> 0) until one succeeds.
  double braking_deceleration = 2.0;
  double retry_period = 1.0;
  // m: replan when the remaining trajectory's worst whole-body surface clearance in
  // the latest map drops below this (0: only when a body touches a solid).
  double collision_clearance = 0.0;
  // m: a goal whose hanging system has less surface clearance than this is rejected
  // as inside an obstacle.
  double goal_clearance = 0.1;
  // Without --scenario (map from the mapper): the region the planner may use, m.
  Eigen::Vector3d bounds_min{-10.0, -10.0, 0.0};
  Eigen::Vector3d bounds_max{10.0, 10.0, 5.0};
  // m, > 0: without --scenario the ESDF covers only the box of the vehicle, the goal and
  // the remaining trajectory grown by this (map_region), not all of the bounds; the
  // whole bounds when a plan finds no path in it.
  double map_margin = 3.0;
  // m, >= 0: without --scenario a plan must keep this whole-body surface clearance in the
  // ESDF, which is all the participant knows of the solids. The field reads up to
  // (sqrt(3) - 1) h / 2 = 0.037 m (h = 0.1 m) more than the distance to the faces of the
  // occupied voxels (a free centre's value is the distance to the nearest occupied centre
  // minus h / 2; that voxel's corner is sqrt(3) h / 2 from it), and interpolation adds
  // more between centres. At 0 the geb079 north_room trip came 3 mm into the map's
  // leaves; at 0.05 all six trips keep 8 mm or more (docs/benchmarks.md, "Map updates").
  double map_clearance = 0.05;
  // s, >= 0: a restarted planner (a crash, a respawn) takes up the goal it had accepted
  // if that is at most this old; 0: it forgets. The goal is kept in `goal_file`
  // (empty: /tmp/autotrans-goal-<domain>-<vehicle>) from its acceptance until the planner
  // stops cleanly, so a clean stop and start never flies to an old goal.
  double goal_memory_s = 60.0;
  std::string goal_file;

  // Throws std::invalid_argument naming the field ("ParticipantParams.look_ahead").
  void validate() const;

  static runtime::ParamSchema schema();
  // Reads the YAML file, then "key=value" overrides; throws runtime::ConfigError
  // (file, line, key) for unknown keys, wrong types and out-of-range values.
  static ParticipantParams from_file(const std::string& yaml_path, const std::vector<std::string>& overrides);
};

}  // namespace autotrans::planner
