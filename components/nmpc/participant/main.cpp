// autotrans-nmpc: the NMPC on the bus (glue only; the controller is autotrans_nmpc,
// the references come from autotrans_control_reference).
//
// Reads <vehicle>/state, <vehicle>/trajectory and <vehicle>/external_forces;
// publishes <vehicle>/rate_thrust_command every 1/rate_hz seconds of the node's
// clock (or tracks `trajectory_file` from `trajectory_start_s`); a replanned trajectory takes over at its
// start, the one before it until then (trajectory_schedule.hpp). Until a trajectory arrives it holds the hover reference at the payload
// position of the first state it sees. Each period: feedback on the latest state,
// publish u_0 (thrust, body rates, and the feed-forward angular acceleration
// (u_1 - u_0) / step of the predicted rates), shift the iterate by one period,
// reference for the next period, prepare. A non-finite command is counted and not
// published. State gone (docs/reliability.md): a state older than state_max_age_s by
// the clock in use is not flown on; the NMPC publishes nothing (autotrans-indi's
// failsafe takes over when the commands stop), says so in its heartbeat, and starts
// its iterate afresh from the first fresh state. Every 1/tracking_status_rate_hz it
// publishes <vehicle>/tracking_status: how far the payload and the quadrotor are from
// their references, and whether the payload is past tracking_error_bound, which makes
// the planner replan from the measured state (docs/reliability.md, the handshake).
//
//   autotrans-nmpc [--config FILE] [--set key=value ...] [runtime flags]
#include <cmath>
#include <cstdio>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/control_reference/reference_sampler.hpp"
#include "autotrans/control_reference/trajectory_schedule.hpp"
#include "autotrans/nmpc/nmpc.hpp"
#include "autotrans/runtime/message_helpers.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

runtime::ParamSchema nmpc_schema() {
  const nmpc::NmpcParams d;
  const nmpc::ErrorState q = nmpc::default_state_weight();
  const nmpc::Input h = nmpc::default_input_weight();
  runtime::ParamSchema s;
  s.number("rate_hz", 100, 1, 1000, "control rate, Hz");
  s.integer("horizon", d.horizon, 1, 200, "shooting intervals N");
  s.number("step_s", d.step, 1e-3, 1.0, "length of one interval, s");
  s.number("weight.quad_position", q(0), 0, 1e6, "Q of x_Q, 1/m^2");
  s.number("weight.payload_position", q(3), 0, 1e6, "Q of x_L, 1/m^2");
  s.number("weight.quad_velocity", q(6), 0, 1e6, "Q of v_Q, s^2/m^2");
  s.number("weight.payload_velocity", q(9), 0, 1e6, "Q of v_L, s^2/m^2");
  s.number("weight.cable_direction", q(12), 0, 1e6, "Q of rho");
  s.number("weight.cable_rate", q(15), 0, 1e6, "Q of rho_dot, s^2");
  s.number("weight.attitude", q(18), 0, 1e6, "Q of the attitude error, 1/rad^2");
  s.number("weight.thrust", h(0), 1e-9, 1e6, "H of the thrust, 1/N^2");
  s.number("weight.body_rates", h(1), 1e-9, 1e6, "H of the body rates, s^2/rad^2");
  s.number("state_decay", d.state_decay, 0, 100, "b_x (eq. (23))");
  s.number("input_decay", d.input_decay, 0, 100, "b_u (eq. (23))");
  s.number("terminal_factor", d.terminal_factor, 0, 1e6, "Q_e = terminal_factor exp(-b_x) Q");
  s.number("thrust_min", d.thrust_min, 0, 1000, "N");
  s.number("thrust_max", d.thrust_max, 0, 1000, "N");
  s.number("rate_max", d.rate_max, 0.01, 100, "rad/s per body axis");
  s.integer("qp.max_iterations", d.qp.max_iterations, 1, 1000, "interior-point iterations per RTI");
  s.number("qp.tolerance", d.qp.tolerance, 1e-14, 1, "QP residual tolerance");
  s.text("trajectory_file", "", {}, "autotrans-trajectory/1 file to track without a planner (empty: none)");
  s.number("trajectory_start_s", 0, 0, 1e9, "clock time at which trajectory_file's t = 0, s");
  s.number("max_yaw_rate", 1.0, 1e-3, 100, "the yaw reference turns toward a trajectory's yaw at most this fast, rad/s");
  s.boolean("use_external_forces", true, "feed external_forces to the model (false: the ablation without force)");
  s.number("external_forces_max_age_s", 0.5, 1e-3, 1e3,
           "an external_forces sample older than this (clock in use) is dropped: the model flies without, s");
  s.number("state_max_age_s", 0.05, 1e-3, 10,
           "a state older than this (clock in use) is not flown on: no command is published, s");
  s.number("tracking_error_bound", 0.3, 1e-3, 100,
           "payload tracking error past which tracking_status says exceeded (the planner replans), m");
  s.number("tracking_status_rate_hz", 10, 0.1, 1000, "rate of tracking_status, Hz");
  return s;
}

nmpc::NmpcParams nmpc_params(const runtime::Params& p, const nmpc::ModelParams& model) {
  nmpc::NmpcParams n;
  n.horizon = static_cast<int>(p.integer("horizon"));
  n.step = p.number("step_s");
  const char* blocks[] = {"quad_position", "payload_position", "quad_velocity", "payload_velocity",
                          "cable_direction", "cable_rate", "attitude"};
  for (int b = 0; b < 7; ++b) n.state_weight.segment<3>(3 * b).setConstant(p.number(std::string("weight.") + blocks[b]));
  n.input_weight << p.number("weight.thrust"), Eigen::Vector3d::Constant(p.number("weight.body_rates"));
  n.state_decay = p.number("state_decay");
  n.input_decay = p.number("input_decay");
  n.terminal_factor = p.number("terminal_factor");
  n.thrust_min = p.number("thrust_min");
  n.thrust_max = p.number("thrust_max");
  n.rate_max = p.number("rate_max");
  n.qp.max_iterations = static_cast<int>(p.integer("qp.max_iterations"));
  n.qp.tolerance = p.number("qp.tolerance");
  n.model = model;
  return n;
}

Eigen::Vector3d eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

nmpc::State state_of(const msg::VehicleState& m) {
  using namespace nmpc::index;
  nmpc::State x;
  x.segment<3>(kQuadPosition) = eigen(m.quad_position());
  x.segment<3>(kPayloadPosition) = eigen(m.payload_position());
  x.segment<3>(kQuadVelocity) = eigen(m.quad_velocity());
  x.segment<3>(kPayloadVelocity) = eigen(m.payload_velocity());
  x.segment<3>(kCableDirection) = eigen(m.cable_direction());
  x.segment<3>(kCableRate) = eigen(m.cable_direction_rate());
  const auto& q = m.quad_attitude();
  x.segment<4>(kAttitude) = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()).normalized();
  return x;
}

int run(std::vector<std::string> args) {
  runtime::Params params = runtime::load_participant_params(
      nmpc_schema(), runtime::config_dir() + "/nmpc.yaml", args);
  auto node_options = runtime::node_options_from_args("nmpc", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  const vehicle::Vehicle flown = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  const nmpc::ModelParams model = control_config::model_of(flown);
  const nmpc::NmpcParams controller_params = nmpc_params(params, model);
  try {
    controller_params.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError("", 0, "nmpc parameters", error.what());
  }
  const bool use_forces = params.boolean("use_external_forces");
  const double forces_max_age_s = params.number("external_forces_max_age_s");
  bool forces_stale = false;
  const double state_max_age_s = params.number("state_max_age_s");
  bool state_stale = false;
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / params.number("rate_hz")));
  const double period_s = static_cast<double>(period.count()) * 1e-9;
  if (period_s > controller_params.step) throw ConfigError("", 0, "rate_hz", "the period must not exceed step_s");

  nmpc::Nmpc controller(controller_params);
  planner::PayloadTrajectory trajectory_from_file;
  double file_yaw = 0;
  const control_reference::ReferenceSampler sampler(model);
  std::vector<nmpc::ReferencePoint> nodes(static_cast<size_t>(controller_params.horizon + 1));

  runtime::Node node(node_options);
  auto state = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto trajectory_sub = node.subscribe<msg::Trajectory>(node.ns("trajectory"), QosProfile::Latched);
  auto forces = node.subscribe<msg::ExternalForces>(node.ns("external_forces"), QosProfile::Sensor);
  auto command_pub = node.publisher<msg::RateThrustCommand>(node.ns("rate_thrust_command"), QosProfile::Setpoint);
  auto tracking_pub = node.publisher<msg::TrackingStatus>(node.ns("tracking_status"), QosProfile::Sensor);
  const double tracking_bound = params.number("tracking_error_bound");
  const auto tracking_period = std::chrono::nanoseconds(std::llround(1e9 / params.number("tracking_status_rate_hz")));
  int64_t next_tracking_ns = 0;

  if (const std::string file = params.text("trajectory_file"); !file.empty()) {
    const planner::TrajectoryFile loaded = planner::read_trajectory_file(file);
    if (loaded.status != "ok") throw ConfigError(file, 0, "status", "the trajectory file did not succeed: " + loaded.reason);
    // A trajectory planned for another cable, other masses or limits is not flown.
    if (const auto mismatches = vehicle::planning_mismatches(loaded.vehicle, flown); !mismatches.empty())
      throw ConfigError(file, 0, "vehicle", "planned for another vehicle than config/vehicle.yaml: " + mismatches.front());
    trajectory_from_file = loaded.trajectory;
    file_yaw = loaded.yaw.value;
  }
  bool started = false;
  Eigen::Vector3d hover_position = Eigen::Vector3d::Zero();
  double hover_yaw = 0;
  uint64_t trajectory_seq = 0;
  // Trajectories on the topic follow the file's, each in force from its start on
  // (a replan's starts look_ahead after its receipt: trajectory_schedule.hpp).
  control_reference::TrajectorySchedule schedule;
  if (!trajectory_from_file.empty())
    schedule.receive({trajectory_from_file, std::llround(params.number("trajectory_start_s") * 1e9), file_yaw});
  uint64_t skipped = 0, qp_failures = 0, published = 0;

  // Reference of the nodes at clock time t_ns + k step.
  // The yaw asked of the NMPC turns toward the trajectory's at most max_yaw_rate, from the
  // measured heading at the start (yaw_limiter.hpp): a replan's new yaw is no step.
  control_reference::YawLimiter yaw(params.number("max_yaw_rate"));
  auto set_reference = [&](int64_t t_ns) {
    schedule.advance(t_ns);
    yaw.update(schedule.empty() ? hover_yaw : schedule.in_force(t_ns)->yaw, t_ns);
    if (schedule.empty()) {
      sampler.hover(hover_position, yaw.reference(), nodes);
    } else {
      schedule.sample(sampler, t_ns, controller_params.step, yaw, nodes);
    }
    controller.set_reference(nodes);
  };

  // The heartbeat from the two freshness flags; the state's comes first.
  auto report = [&] {
    if (state_stale) node.set_state(msg::PARTICIPANT_DEGRADED, "state stale: not commanding");
    else if (forces_stale) node.set_state(msg::PARTICIPANT_DEGRADED, "external forces stale: flying without them");
    else node.set_state(msg::PARTICIPANT_RUNNING, "controlling");
  };
  node.every(period, [&] {
    const auto measured = state->latest();
    if (!measured) return;
    const nmpc::State x = state_of(*measured);
    const double state_age_s = 1e-9 * static_cast<double>(node.now_ns() - static_cast<int64_t>(measured->header().stamp_ns()));
    if ((state_age_s > state_max_age_s) != state_stale) {
      state_stale = !state_stale;
      if (state_stale) {
        spdlog::warn("state {:.3f} s old (limit {:.3f} s): not commanding", state_age_s, state_max_age_s);
      } else {
        spdlog::info("state fresh again: commanding from it");
        if (started) {
          controller.initialize(x);
          controller.prepare();
        }
      }
      report();
    }
    if (state_stale) return;
    if (auto t = trajectory_sub->latest(); t && t->header().seq() != trajectory_seq) {
      trajectory_seq = t->header().seq();
      try {
        if (t->status() != msg::PLAN_OK) throw std::invalid_argument("status is not PLAN_OK");
        control_reference::ScheduledTrajectory next{trajectory_message::from_message(*t), t->start_time_ns(),
                                                    t->yaw_value()};
        spdlog::info("tracking a trajectory of {} pieces, {:.2f} s, from t = {:.3f} s", next.trajectory.pieces().size(),
                     next.trajectory.duration(), static_cast<double>(next.start_ns) * 1e-9);
        schedule.receive(std::move(next));
      } catch (const std::invalid_argument& error) {
        spdlog::warn("ignoring trajectory {}: {}", trajectory_seq, error.what());
      }
    }
    if (!started) {
      hover_position = x.segment<3>(nmpc::index::kPayloadPosition);
      hover_yaw = control_reference::zxy_yaw(Eigen::Quaterniond(x(18), x(19), x(20), x(21)));
      yaw.reset(hover_yaw, node.now_ns());
      set_reference(node.now_ns());
      controller.initialize(x);
      controller.prepare();
      started = true;
      report();
    }
    // Estimator gone (docs/reliability.md): a force older than its age limit is dropped,
    // and the heartbeat says so until a fresh one arrives.
    nmpc::ExternalForces external;
    if (use_forces) {
      if (auto f = forces->latest()) {
        const double age_s = 1e-9 * static_cast<double>(node.now_ns() - f->header().stamp_ns());
        const bool fresh = age_s <= forces_max_age_s;
        if (fresh) {
          external.on_quad = eigen(f->force_quad());
          external.on_payload = eigen(f->force_payload());
        }
        if (fresh == forces_stale) {
          forces_stale = !fresh;
          if (forces_stale) spdlog::warn("external forces {:.2f} s old (limit {:.2f} s): flying without them", age_s, forces_max_age_s);
          else spdlog::info("external forces fresh again");
          report();
        }
      }
    }
    controller.set_external_forces(external);
    // Node 0's reference is this cycle's (set for now at the end of the last one).
    if (const int64_t now_ns = node.now_ns(); now_ns >= next_tracking_ns) {
      next_tracking_ns = now_ns + tracking_period.count();
      msg::TrackingStatus status;
      status.header().stamp_ns(now_ns);
      status.trajectory_seq(trajectory_seq);
      status.payload_error((x.segment<3>(nmpc::index::kPayloadPosition) -
                            nodes[0].state.segment<3>(nmpc::index::kPayloadPosition)).norm());
      status.quad_error((x.segment<3>(nmpc::index::kQuadPosition) -
                         nodes[0].state.segment<3>(nmpc::index::kQuadPosition)).norm());
      status.bound(tracking_bound);
      status.exceeded(status.payload_error() > tracking_bound);
      tracking_pub->publish(status);
    }
    const nmpc::Input u = controller.feedback(x);
    if (!controller.last_qp_result().converged) ++qp_failures;
    const auto& inputs = controller.predicted_inputs();
    const Eigen::Vector3d angular_acceleration =
        inputs.size() > 1 ? Eigen::Vector3d((inputs[1].tail<3>() - inputs[0].tail<3>()) / controller_params.step)
                          : Eigen::Vector3d::Zero();
    msg::RateThrustCommand command;
    command.header().stamp_ns(node.now_ns());
    command.header().frame_id("body");
    command.collective_thrust(std::max(0.0, u(0)));
    command.body_rates(runtime::vector3(u(1), u(2), u(3)));
    command.angular_acceleration(
        runtime::vector3(angular_acceleration.x(), angular_acceleration.y(), angular_acceleration.z()));
    if (u.allFinite() && angular_acceleration.allFinite()) {
      if (command_pub->publish(command)) ++published;
    } else {
      ++skipped;
      spdlog::error("non-finite NMPC output skipped ({} so far); re-initialising on the measured state", skipped);
      controller.initialize(x);
    }
    controller.shift(period_s);
    set_reference(node.now_ns() + period.count());
    controller.prepare();
  });
  node.spin();
  std::printf("nmpc: %llu commands published, %llu non-finite skipped, %llu QPs not converged, %llu samples rejected\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(skipped),
              static_cast<unsigned long long>(qp_failures),
              static_cast<unsigned long long>(node.counters().rejected.load()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runtime::participant_main("autotrans-nmpc", argc, argv, run); }
