// autotrans-planner: the AutoTrans planner on the bus. Reads `<vehicle>/goal`,
// `<vehicle>/state` and `<vehicle>/map` (OctoMap blobs from the mapper; with --scenario
// FILE the scenario's known solids instead) and publishes `<vehicle>/trajectory` and
// `<vehicle>/planner_status` (docs/contract.md).
//
// Every replan_period (config/planner_participant.yaml) it: applies a new map version
// and keeps the ESDF over the local box of vehicle, goal and trajectory (MapField; the
// whole bounds when a plan finds no path in it); takes a new goal (rejected with a status, keeping the current
// trajectory, when outside the bounds or inside an obstacle; non-finite goals never
// arrive: the runtime drops and counts them, the status reports the count); and replans
//  - on a new goal or when the remaining trajectory touches a solid of the new map: from
//    the current reference at now + look_ahead (x_L, v_L, a_L, j_L of the trajectory
//    being flown there: the controller sees no jump), or from the measured payload
//    position and velocity when nothing is being flown yet;
//  - when the NMPC's tracking_status says the payload is past its bound (stamped after
//    the latest trajectory took over, at most tracking_status_max_age_s old), or when the
//    payload is more than drift_threshold from the reference (a check of its own, for an
//    NMPC that says nothing): from the measured payload position and velocity (with the
//    reference's acceleration and jerk), since a plan from the reference would keep the
//    drift.
// Unless the map put it in collision, the trajectory being flown is the first seed of the
// replan (plan_from_state's continuation), so a swing under way is continued.
// A failed plan keeps the current trajectory and says why in the status.
// The accepted goal is remembered (goal_memory.hpp): a planner restarted after a crash
// takes it up again if it is at most goal_memory_s old; a clean stop forgets it.
//
// The vehicle planned for is config/vehicle.yaml (of AUTOTRANS_CONFIG_DIR), the one the
// controllers and the simulator read; a --scenario that names another vehicle file whose
// planning quantities differ is refused at start (exit 2), so plan and flight cannot
// disagree on the cable or the limits.
//
//   autotrans-planner [--scenario FILE] [--set KEY=VALUE ...] [runtime flags]
// KEY is a config/planner.yaml key, or participant.KEY for config/planner_participant.yaml.
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>

#include "autotrans/planner/goal_memory.hpp"
#include "autotrans/planner/map_field.hpp"
#include "autotrans/planner/octomap_map.hpp"
#include "autotrans/planner/participant_params.hpp"
#include "autotrans/control_reference/trajectory_schedule.hpp"
#include "autotrans/planner/replan.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/runtime/sample_queue.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans;
using planner::BoundaryState;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

// Map updates that may wait for the next period (10 Hz updates: 1 or 2; a plan of a few
// seconds: tens). Beyond that the oldest is dropped, and the map waits for a full one.
constexpr std::size_t kQueuedMapUpdates = 64;

struct Options {
  std::string scenario;
  std::vector<std::string> planner_sets, participant_sets;
};

// Takes --scenario FILE and --set KEY=VALUE out of args; the rest is for the runtime.
Options parse(std::vector<std::string>& args) {
  Options options;
  std::vector<std::string> rest;
  for (auto it = args.begin(); it != args.end(); ++it) {
    if (*it != "--scenario" && *it != "--set") {
      rest.push_back(*it);
      continue;
    }
    if (std::next(it) == args.end()) throw ConfigError("", 0, *it, "needs a value");
    const std::string flag = *it, value = *++it;
    if (flag == "--scenario")
      options.scenario = value;
    else if (value.rfind("participant.", 0) == 0)
      options.participant_sets.push_back(value.substr(12));
    else
      options.planner_sets.push_back(value);
  }
  args = std::move(rest);
  return options;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Eigen::Vector3d vec(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

// The participant's state between periods; runs on the spin thread only.
class PlannerParticipant {
 public:
  PlannerParticipant(runtime::Node& node, const Options& options, const vehicle::Vehicle& vehicle,
                     planner::PlannerParams planner_params, planner::ParticipantParams params)
      : node_(node), vehicle_(vehicle), planner_params_(std::move(planner_params)), params_(params) {
    if (!options.scenario.empty()) {
      try {
        world_ = std::make_unique<scenario::World>(scenario::load_scenario(options.scenario));
      } catch (const scenario::ScenarioError& error) {
        throw ConfigError(error.file(), error.line(), error.key(), error.what());
      }
      if (const auto& named = world_->scenario().vehicle) vehicle::require_same_vehicle(*named, vehicle_, options.scenario);
      const auto start = std::chrono::steady_clock::now();
      const scenario::Bounds& b = world_->scenario().bounds;
      esdf_ = std::make_unique<planner::Esdf>(*world_, b.min, b.max, planner_params_.esdf);
      map_ms_ = ms_since(start);
    } else {
      scenario::Scenario region;
      region.name = "map";
      region.bounds = {params_.bounds_min, params_.bounds_max};
      region.start.payload = region.goal.payload = 0.5 * (params_.bounds_min + params_.bounds_max);
      world_ = std::make_unique<scenario::World>(region);
      map_field_.emplace(region.bounds, params_.map_margin, vehicle_.cable_length + vehicle_.quad_radius,
                         planner_params_.esdf);
      octomap_ = planner::OctomapMap(planner::MapUpdateLimits{region.bounds});
      maps_ = std::make_unique<runtime::SampleQueue<msg::MapUpdate>>(node, node.ns("map"), QosProfile::Latched,
                                                                     kQueuedMapUpdates);
    }
    goals_ = node.subscribe<msg::Goal>(node.ns("goal"), QosProfile::Latched);
    goal_file_ = params_.goal_file.empty() ? "/tmp/autotrans-goal-" + std::to_string(node.options().domain_id) + "-" +
                                                 node.vehicle()
                                           : params_.goal_file;
    if (params_.goal_memory_s > 0) {
      std::string why;
      if (auto remembered = planner::recall_goal(goal_file_, params_.goal_memory_s, unix_ns(), &why)) {
        msg::Goal goal;
        goal.header().stamp_ns(remembered->stamp_ns);
        goal.header().seq(remembered->seq);
        goal.payload_position().x(remembered->payload.x());
        goal.payload_position().y(remembered->payload.y());
        goal.payload_position().z(remembered->payload.z());
        goal.yaw(remembered->yaw);
        goal_ = goal;
        handled_goal_ = {remembered->stamp_ns, remembered->seq};  // the same sample, if still latched, is not new
        resume_goal_ = true;
        spdlog::info("took up the goal ({:.3f}, {:.3f}, {:.3f}) accepted before a restart, from {}",
                     remembered->payload.x(), remembered->payload.y(), remembered->payload.z(), goal_file_);
      } else if (why != "none") {
        spdlog::warn("no goal taken up: {}", why);
      }
    }
    states_ = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
    tracking_ = node.subscribe<msg::TrackingStatus>(node.ns("tracking_status"), QosProfile::Sensor);
    trajectory_pub_ = node.publisher<msg::Trajectory>(node.ns("trajectory"), QosProfile::Latched);
    status_pub_ = node.publisher<msg::PlannerStatus>(node.ns("planner_status"), QosProfile::Latched);
  }

  void step() {
    const int64_t now = node_.now_ns();
    const bool map_changed = update_map();
    if (maps_ && octomap_.empty()) return report(msg::PLANNER_IDLE, "waiting for a map on " + node_.ns("map"));
    count_rejected_goals();
    auto state = states_->latest();
    // A state older than state_max_age_s (the state estimator gone) is not planned from:
    // a first plan waits for a fresh one, a replan starts from the reference.
    if (state) {
      const double age_s = seconds_between(static_cast<int64_t>(state->header().stamp_ns()), now);
      if ((age_s > params_.state_max_age_s) != state_stale_) {
        state_stale_ = !state_stale_;
        if (state_stale_) spdlog::warn("state {:.2f} s old (limit {:.2f} s): not planned from", age_s, params_.state_max_age_s);
        else spdlog::info("state fresh again");
      }
      if (state_stale_) state.reset();
    }
    const double t_now = current_ ? seconds_between(current_start_ns_, now) : 0.0;
    std::optional<std::string> why;
    if (auto goal = goals_->latest(); goal && is_new(*goal)) {
      handled_goal_ = {goal->header().stamp_ns(), goal->header().seq()};
      const Eigen::Vector3d target = vec(goal->payload_position());
      ensure_field(needed_points(state, t_now, target.allFinite() ? std::optional(target) : std::nullopt));
      if (auto rejection = planner::goal_rejection(target, world_->scenario().bounds, field(), vehicle_,
                                                    params_.goal_clearance)) {
        ++goals_rejected_;
        return report(msg::PLANNER_GOAL_REJECTED, *rejection, goal->header().seq());
      }
      goal_ = *goal;
      why = "new goal";
      remember(*goal);
    }
    if (!why && resume_goal_ && goal_) why = "the goal accepted before a restart";
    if (!why && goal_waiting_for_state_ && goal_) why = "new goal";
    if (!goal_) return;
    ensure_field(needed_points(state, t_now, std::nullopt));
    bool current_clear = true;  // the current trajectory may seed the new one (plan_from_state)
    if (!why && current_ && map_changed &&
        planner::min_surface_clearance(*current_, field(), vehicle_, t_now) < params_.collision_clearance) {
      why = "the map (version " + std::to_string(octomap_.version()) + ") shows the trajectory in collision";
      current_clear = false;
    }
    bool from_measurement = !current_;
    // The handshake: the NMPC says the payload is past its tracking bound. Only a status
    // stamped after the latest trajectory took over is about it, and only a fresh one.
    if (auto status = tracking_->latest(); !why && current_ && status && status->exceeded()) {
      const int64_t stamp = static_cast<int64_t>(status->header().stamp_ns());
      if (stamp > current_start_ns_ && seconds_between(stamp, now) <= params_.tracking_status_max_age_s) {
        char text[160];
        std::snprintf(text, sizeof(text), "the NMPC reports the payload %.2f m from its reference (bound %.2f m)",
                      status->payload_error(), status->bound());
        why = text;
        from_measurement = true;
      }
    }
    if (!why && current_ && state &&
        (vec(state->payload_position()) - reference_in_force(now)).norm() > params_.drift_threshold) {
      why = "the payload drifted from the trajectory";
      from_measurement = true;
    }
    if (!why && braking_ && now >= retry_ns_) why = "retrying after a failed plan";
    if (!why) return;
    if (!state && !current_) {
      // A goal that arrives before the first state (the state estimator publishes only
      // once its filters have settled) is planned when the state comes, not dropped.
      goal_waiting_for_state_ = true;
      if (state_stale_) return report(msg::PLANNER_IDLE, "waiting for a fresh vehicle state on " + node_.ns("state"));
      return report(msg::PLANNER_IDLE, "waiting for the vehicle state on " + node_.ns("state"));
    }
    goal_waiting_for_state_ = false;
    resume_goal_ = false;
    replan(*why, now, from_measurement, current_clear, state);
  }

  // A clean stop: a later start must not fly to this goal.
  void forget() {
    if (params_.goal_memory_s > 0) planner::forget_goal(goal_file_);
  }

 private:
  static double seconds_between(int64_t from_ns, int64_t to_ns) { return 1e-9 * static_cast<double>(to_ns - from_ns); }
  static int64_t unix_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
  void remember(const msg::Goal& goal) {
    if (params_.goal_memory_s <= 0) return;
    try {
      planner::remember_goal(goal_file_, {goal.header().stamp_ns(), goal.header().seq(), vec(goal.payload_position()),
                                          goal.yaw(), unix_ns()});
    } catch (const std::exception& error) {
      spdlog::warn("{}: a restart will not take up this goal", error.what());
    }
  }

  // The payload position the NMPC is tracking at `now_ns` (drift is measured against it,
  // not against a replan that has not taken over yet).
  Eigen::Vector3d reference_in_force(int64_t now_ns) {
    published_.advance(now_ns);
    const control_reference::ScheduledTrajectory* flown = published_.in_force(now_ns);
    return flown->trajectory.position(seconds_between(flown->start_ns, now_ns));
  }

  bool is_new(const msg::Goal& goal) const {
    return !handled_goal_ || handled_goal_->first != goal.header().stamp_ns() ||
           handled_goal_->second != goal.header().seq();
  }

  // Applies every map update received since the last period, in order (the ESDF follows
  // in ensure_field). An increment that does not apply (a version missed, a late join
  // that began with an increment, one over the limits) leaves the map as it was, and the
  // increments after it are ignored until the next full map (the mapper sends one every
  // full_period_s): an increment is never applied to another base. True when it changed.
  bool update_map() {
    if (!maps_) return false;
    bool changed = false;
    for (const msg::MapUpdate& update : maps_->take()) {
      if (!update.full() && waiting_for_full_map_) continue;
      if (auto error = octomap_.apply(update.octomap_binary(), update.full(), update.version(), update.base_version(),
                                      update.resolution())) {
        spdlog::warn("{}; increments are ignored until the next full map", *error);
        waiting_for_full_map_ = true;
        continue;
      }
      waiting_for_full_map_ = false;
      changed = true;
    }
    if (changed) map_field_->map_changed();
    return changed;
  }

  // Map mode: the local field covers `points` (map_field.hpp). Scenario mode: nothing to do.
  void ensure_field(const std::vector<Eigen::Vector3d>& points) {
    if (map_field_ && map_field_->cover(octomap_, points)) map_ms_ = map_field_->build_ms();
  }
  void ensure_whole_field() {
    if (map_field_ && map_field_->cover_whole(octomap_)) map_ms_ = map_field_->build_ms();
  }
  const planner::Esdf& field() const { return map_field_ ? map_field_->esdf() : *esdf_; }

  // Payload positions the field must cover: the rest of the trajectory being flown, the
  // vehicle, the accepted goal and a goal under consideration.
  std::vector<Eigen::Vector3d> needed_points(const std::optional<msg::VehicleState>& state, double t_now,
                                             const std::optional<Eigen::Vector3d>& new_goal) const {
    std::vector<Eigen::Vector3d> points;
    if (current_) points = planner::sampled_positions(*current_, t_now);
    if (state) points.push_back(vec(state->payload_position()));
    if (goal_) points.push_back(vec(goal_->payload_position()));
    if (new_goal) points.push_back(*new_goal);
    return points;
  }

  void count_rejected_goals() {
    const uint64_t dropped = goals_->rejected();
    if (dropped == dropped_goals_seen_) return;
    dropped_goals_seen_ = dropped;
    report(msg::PLANNER_GOAL_REJECTED,
           "goal rejected: " + std::to_string(dropped) +
               " goal sample(s) with a non-finite or invalid field dropped so far; publish finite coordinates");
  }

  void replan(const std::string& why, int64_t now, bool from_measurement, bool current_clear,
              const std::optional<msg::VehicleState>& state) {
    report(msg::PLANNER_PLANNING, "planning: " + why, goal_->header().seq());
    planner::ReplanRequest request;
    request.goal = vec(goal_->payload_position());
    request.yaw = goal_->yaw();
    if (map_field_) request.min_field_clearance = params_.map_clearance;  // the field is all it knows
    int64_t switch_ns = now;
    if (current_) {
      // From the reference, the new trajectory continues the one flown from look_ahead on.
      // From a measurement it starts now, where the vehicle was measured: starting it
      // look_ahead later from the position measured now would set the reference back by
      // look_ahead x speed at the switch (0.6 m at 2 m/s), a drift of its own.
      if (!from_measurement) switch_ns = now + static_cast<int64_t>(params_.look_ahead * 1e9);
      const double switch_time = seconds_between(current_start_ns_, switch_ns);
      request.head = planner::state_at(*current_, switch_time);
      if (current_clear) {  // a drift or the same goal again: continue the swing under way
        request.continuation = &*current_;
        request.continuation_time = switch_time;
      }
    }
    if (from_measurement && state) {  // position and velocity measured, the rest from the reference (or 0)
      request.head.col(0) = vec(state->payload_position());
      request.head.col(1) = vec(state->payload_velocity());
    }
    planner::ReplanResult result = plan(request);
    if (!result.ok() && map_field_ && !map_field_->whole() && result.file.reason.rfind("no path", 0) == 0) {
      // The way may leave the local field (a door further off than map_margin): the whole bounds.
      spdlog::info("no path in the local map field ({}); planning again over the whole bounds", result.file.reason);
      ensure_whole_field();
      result = plan(request);
    }
    const auto stat = [&](const char* key) {
      const auto it = result.file.stats.find(key);
      return it == result.file.stats.end() ? 0.0 : it->second;
    };
    timings_ = {stat("time_ms.total"), stat("time_ms.frontend"), stat("time_ms.backend")};
    if (!result.ok()) {
      ++plans_failed_;
      std::string fallback = current_ ? "; keeping the current trajectory" : "; no trajectory published";
      if (current_ && (!current_clear || braking_)) {
        // Flying on would meet the solid the map shows: stop (docs/reliability.md), and
        // try again every retry period from where the vehicle is.
        if (!braking_) {
          const planner::PayloadTrajectory stop =
              planner::braking_trajectory(request.head, params_.braking_deceleration, 0.5);
          planner::TrajectoryFile file = result.file;
          file.status = "ok";
          file.reason = "braking: " + result.file.reason;
          file.trajectory = stop;
          auto braking = trajectory_message::to_message(file, switch_ns);
          if (trajectory_pub_->publish(braking)) {
            current_ = stop;
            current_start_ns_ = switch_ns;
            published_.receive({*current_, switch_ns, goal_->yaw()});
          }
        }
        braking_ = true;
        retry_ns_ = now + static_cast<int64_t>(params_.retry_period * 1e9);
        fallback = "; braking to a stop, retrying every " + std::to_string(params_.retry_period).substr(0, 4) + " s";
      }
      return report(msg::PLANNER_FAILED, "planning failed (" + why + "): " + result.file.reason + fallback,
                    goal_->header().seq());
    }
    braking_ = false;
    auto sample = trajectory_message::to_message(result.file, switch_ns);
    if (!trajectory_pub_->publish(sample)) {
      return report(msg::PLANNER_FAILED, "the trajectory could not be published", goal_->header().seq());
    }
    current_ = result.file.trajectory;
    current_start_ns_ = switch_ns;
    published_.receive({*current_, switch_ns, goal_->yaw()});
    ++plans_published_;
    if (switch_ns > now && node_.now_ns() > switch_ns)
      spdlog::warn("planning took longer than look_ahead ({} s): the trajectory starts in the past", params_.look_ahead);
    report(msg::PLANNER_TRACKING, "tracking (" + why + ")", goal_->header().seq());
  }

  planner::ReplanResult plan(const planner::ReplanRequest& request) const {
    planner::ReplanResult result;
    try {
      result = planner::plan_from_state(request, *world_, field(), vehicle_, planner_params_);
    } catch (const std::exception& error) {  // e.g. a head outside the bounds of the check's scenario
      result.file.status = "failed";
      result.file.reason = std::string("cannot plan from the current state: ") + error.what();
    }
    return result;
  }

  void report(msg::PlannerState state, const std::string& reason, uint64_t goal_seq = 0) {
    if (state == last_state_ && reason == last_reason_) return;  // latched topic: on change only
    last_state_ = state;
    last_reason_ = reason;
    msg::PlannerStatus status;
    status.state(state);
    status.reason(reason);
    status.goal_seq(goal_seq);
    status.time_total_ms(timings_[0]);
    status.time_frontend_ms(timings_[1]);
    status.time_backend_ms(timings_[2]);
    status.time_map_ms(map_ms_);
    status_pub_->publish(status);
    node_.set_state(msg::PARTICIPANT_RUNNING, reason + " | trajectories " + std::to_string(plans_published_) +
                                                  ", failed plans " + std::to_string(plans_failed_) +
                                                  ", goals rejected " + std::to_string(goals_rejected_) +
                                                  ", non-finite goals dropped " + std::to_string(dropped_goals_seen_));
    (state == msg::PLANNER_FAILED || state == msg::PLANNER_GOAL_REJECTED ? spdlog::warn("{}", reason)
                                                                            : spdlog::info("{}", reason));
  }

  runtime::Node& node_;
  vehicle::Vehicle vehicle_;
  planner::PlannerParams planner_params_;
  planner::ParticipantParams params_;
  std::unique_ptr<scenario::World> world_;
  std::unique_ptr<planner::Esdf> esdf_;
  planner::OctomapMap octomap_;
  std::optional<planner::MapField> map_field_;  // map mode only
  bool waiting_for_full_map_ = false;  // an increment did not apply (update_map)
  double map_ms_ = 0.0;
  std::unique_ptr<runtime::SampleQueue<msg::MapUpdate>> maps_;
  std::shared_ptr<runtime::Subscription<msg::Goal>> goals_;
  std::shared_ptr<runtime::Subscription<msg::VehicleState>> states_;
  std::shared_ptr<runtime::Subscription<msg::TrackingStatus>> tracking_;
  bool state_stale_ = false;
  std::shared_ptr<runtime::Publisher<msg::Trajectory>> trajectory_pub_;
  std::shared_ptr<runtime::Publisher<msg::PlannerStatus>> status_pub_;
  std::optional<std::pair<int64_t, uint64_t>> handled_goal_;  // (stamp, seq) of the last goal looked at
  std::optional<msg::Goal> goal_;                            // the accepted goal
  std::string goal_file_;                                    // where it is remembered
  bool resume_goal_ = false;                                 // taken up from goal_file_, not planned yet
  bool goal_waiting_for_state_ = false;                      // goal_ accepted, no state to plan from yet
  std::optional<planner::PayloadTrajectory> current_;        // what was published last
  int64_t current_start_ns_ = 0;
  // What the NMPC flies: a trajectory takes over at its start, not when published.
  control_reference::TrajectorySchedule published_;
  uint64_t dropped_goals_seen_ = 0, goals_rejected_ = 0, plans_published_ = 0, plans_failed_ = 0;
  std::array<double, 3> timings_{};
  std::optional<msg::PlannerState> last_state_;
  bool braking_ = false;   // a failed replan left the vehicle stopping (braking_trajectory)
  int64_t retry_ns_ = 0;   // when to plan again from where it is
  std::string last_reason_;
};

int run(std::vector<std::string> args) {
  const Options options = parse(args);
  auto node_options = runtime::node_options_from_args("planner", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  auto planner_params = planner::PlannerParams::from_file(runtime::config_dir() + "/planner.yaml", options.planner_sets);
  const auto params = planner::ParticipantParams::from_file(runtime::config_dir() + "/planner_participant.yaml",
                                                            options.participant_sets);
  // A lockstep flight repeats only if its plans do not depend on how fast this machine is.
  planner_params.search_time_budget_ms = node_options.lockstep ? 0.0 : params.search_time_budget_ms;
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  runtime::Node node(node_options);
  PlannerParticipant participant(node, options, vehicle, planner_params, params);
  node.set_state(msg::PARTICIPANT_RUNNING, "waiting for a goal");
  node.every(std::chrono::nanoseconds(static_cast<int64_t>(params.replan_period * 1e9)), [&] { participant.step(); });
  node.spin();
  participant.forget();
  return 0;
}

}  // namespace

// Exit codes: 0 stopped by a signal, 2 configuration error, 1 any other error.
int main(int argc, char** argv) { return autotrans::runtime::participant_main("autotrans-planner", argc, argv, run); }
