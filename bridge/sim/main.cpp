// autotrans-sim-bridge: the simulator on the bus, in place of a hardware bridge.
// It is the clock master: in lockstep every step waits for the participants due at
// it (docs/lockstep.md); in real time it steps on the wall clock, starting once the
// --participants say they run. It reads `motor_command` (the last valid one is kept: a sample with
// non-finite values is dropped and counted by the runtime; one older than
// bridge_failsafe.motor_command_max_age_s is not applied: the bridge then flies its own
// failsafe, bridge/failsafe, levelling and descending, as a flight controller would) and publishes
// raw sensors only: `mocap`, `imu`, `cable_imu`, `rotor_speeds` and `depth_points`
// (the state estimator turns them into `state`), the exact `ground_truth` (for logs
// and benchmarks, never the control stack) and `clock`.
//
//   autotrans-sim-bridge --scenario FILE [--duration S] [--lockstep] [--participants uav0/indi,...]
//                        [--set key=value ...] [--log truth.csv] [runtime flags]
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <thread>

#include "autotrans/bridge/failsafe.hpp"
#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/runtime/lockstep.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/sim/crash.hpp"
#include "autotrans/sim/truth_log.hpp"
#include "messages.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

struct BridgeOptions {
  std::string scenario;
  double duration = 0;  // 0: until stopped
  bool lockstep = false;
  std::vector<std::string> participants;
  std::vector<std::string> sets;
  std::string log;
  double ground_truth_rate_hz = 1000;
};

BridgeOptions parse(std::vector<std::string>& args) {
  BridgeOptions options;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw ConfigError("", 0, flag, "needs a value");
      return args[++i];
    };
    if (flag == "--scenario") {
      options.scenario = value();
    } else if (flag == "--duration") {
      options.duration = std::stod(value());
    } else if (flag == "--lockstep") {
      options.lockstep = true;
    } else if (flag == "--participants") {
      std::stringstream list(value());
      for (std::string name; std::getline(list, name, ',');)
        if (!name.empty()) options.participants.push_back(name);
    } else if (flag == "--set") {
      options.sets.push_back(value());
    } else if (flag == "--log") {
      options.log = value();
    } else if (flag == "--ground-truth-rate") {
      options.ground_truth_rate_hz = std::stod(value());
    } else {
      rest.push_back(flag);
    }
  }
  args = rest;
  if (options.scenario.empty()) throw ConfigError("", 0, "--scenario", "required");
  if (!(options.duration >= 0)) throw ConfigError("", 0, "--duration", "must not be negative");
  return options;
}

int run(std::vector<std::string> args) {
  BridgeOptions bridge = parse(args);
  auto node_options = runtime::node_options_from_args("sim", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  node_options.clock = runtime::ClockSource::Master;
  node_options.lockstep = bridge.lockstep;
  // Of a broken secured link the other side restarts, unless it cannot (a tool): a new
  // simulator would start the flight over.
  if (node_options.relink_role == runtime::RelinkRole::Restartable) node_options.relink_role = runtime::RelinkRole::Bridge;

  scenario::Scenario world;
  try {
    world = scenario::load_scenario(bridge.scenario);
  } catch (const scenario::ScenarioError& error) {
    throw ConfigError(error.file(), error.line(), error.key(), error.what());
  }
  const std::string vehicle_file = runtime::config_dir() + "/vehicle.yaml";
  // The participants of this vehicle fly config/vehicle.yaml; a scenario for another is refused.
  if (world.vehicle) vehicle::require_same_vehicle(*world.vehicle, vehicle::load_vehicle_file(vehicle_file), bridge.scenario);
  runtime::Params vehicle_params(vehicle::vehicle_schema()), sim_params(sim::sim_schema());
  vehicle_params.load_file(vehicle_file);
  sim_params.load_file(runtime::config_dir() + "/sim.yaml");
  for (const auto& assignment : bridge.sets) {
    if (assignment.rfind("vehicle.", 0) == 0) {  // the simulated vehicle only: a deliberate model mismatch
      vehicle_params.set_from_string(assignment.substr(8), "--set");
    } else {
      sim_params.set_from_string(assignment, "--set");
    }
  }
  sim::Simulator simulator(vehicle::vehicle_from(vehicle_params), sim::sim_from(sim_params));
  const sim::CrashDetector crashes(world, simulator.true_vehicle());
  // INDI gone: the bridge's own failsafe, on the nominal vehicle (what a flight controller
  // is configured with) and the simulator's state (its estimate).
  bridge::FailsafeParams failsafe_params;
  {
    const vehicle::Vehicle nominal = vehicle::vehicle_from(vehicle_params);
    failsafe_params.motor_command_max_age_s = sim_params.number("bridge_failsafe.motor_command_max_age_s");
    failsafe_params.level.mass = nominal.quad_mass + nominal.payload_mass;
    failsafe_params.level.gravity = nominal.gravity;
    failsafe_params.level.thrust_min = nominal.thrust_min;
    failsafe_params.level.thrust_max = nominal.thrust_max;
    failsafe_params.level.descent_delay = 0;
    failsafe_params.level.descent_speed = sim_params.number("bridge_failsafe.descent_speed");
    failsafe_params.level.level_gain = sim_params.number("bridge_failsafe.level_gain");
    failsafe_params.level.velocity_gain = sim_params.number("bridge_failsafe.velocity_gain");
    failsafe_params.rate_pid.loop = control_config::rate_loop_of(nominal);
    failsafe_params.rate_pid.sample_rate_hz = 1.0 / simulator.params().step;
    const double p = sim_params.number("bridge_failsafe.rate_p"), i = sim_params.number("bridge_failsafe.rate_i");
    failsafe_params.rate_pid.gains.p = Eigen::Vector3d(p, p, sim_params.number("bridge_failsafe.yaw_p"));
    failsafe_params.rate_pid.gains.i = Eigen::Vector3d(i, i, sim_params.number("bridge_failsafe.yaw_i"));
    try {
      failsafe_params.validate();
    } catch (const std::invalid_argument& error) {
      throw ConfigError(runtime::config_dir() + "/sim.yaml", 0, "bridge_failsafe", error.what());
    }
  }
  bridge::Failsafe failsafe(failsafe_params);
  bool failsafe_active = false;
  uint64_t failsafe_steps = 0;
  simulator.reset(world.start.payload, world.start.yaw);
  const double step = simulator.params().step;
  const auto truth_every = static_cast<uint64_t>(std::max(1.0, std::round(1.0 / (bridge.ground_truth_rate_hz * step))));

  runtime::Node node(node_options);
  auto truth_pub = node.publisher<msg::VehicleState>(node.ns("ground_truth"), QosProfile::Sensor);
  auto mocap_pub = node.publisher<msg::MotionCapture>(node.ns("mocap"), QosProfile::Sensor);
  auto imu_pub = node.publisher<msg::ImuSample>(node.ns("imu"), QosProfile::Sensor);
  auto cable_imu_pub = node.publisher<msg::ImuSample>(node.ns("cable_imu"), QosProfile::Sensor);
  auto rotor_pub = node.publisher<msg::RotorSpeeds>(node.ns("rotor_speeds"), QosProfile::Sensor);
  auto depth_pub = node.publisher<msg::PointCloud>(node.ns("depth_points"), QosProfile::Sensor);
  sim::DepthCamera camera(simulator.params().depth, simulator.params().seed * 8 + 4);
  const auto depth_every = static_cast<uint64_t>(std::llround(1.0 / (simulator.params().depth.rate_hz * step)));
  sim::DepthFrame frame;
  auto motor_commands = node.subscribe<msg::MotorCommand>(node.ns("motor_command"), QosProfile::Setpoint);
  // A member is gone after three of its heartbeats (1 s apart by default) did not come.
  const double member_timeout_s = std::max(3.0, 3.0 * node_options.heartbeat_period_s);
  runtime::LockstepMaster master(node, std::chrono::nanoseconds(bridge::to_ns(step)), bridge.lockstep,
                                 bridge.participants,
                                 std::chrono::nanoseconds(bridge::to_ns(node_options.lockstep_timeout_s)),
                                 std::chrono::nanoseconds(bridge::to_ns(member_timeout_s)));
  // Secured: no step before the links to the participants started with it are up (a
  // broken one that is this bridge's to renew ends it here, for its launcher to restart).
  if (!node.await_secure_links()) return 0;
  // Real time with --participants: the vehicle is held (no step) until each of them says
  // it is running, as a vehicle stays on the ground until its stack is up; one that
  // starts late (restarted for a secured link) does not find it already falling.
  if (!bridge.lockstep && !bridge.participants.empty() && !master.wait_until_started(std::chrono::seconds(60))) {
    std::string missing;
    for (const auto& name : master.not_started()) missing += " " + name;
    spdlog::warn("participants not running after 60 s:{}; simulating anyway", missing);
  }
  if (bridge.lockstep && !master.wait_for_participants(std::chrono::seconds(60))) {
    std::string missing;
    for (const auto& name : master.missing()) missing += " " + name;
    spdlog::error("lockstep participants did not join within 60 s:{}", missing);
    return 1;
  }
  std::unique_ptr<sim::TruthLog> log;
  if (!bridge.log.empty())
    log = std::make_unique<sim::TruthLog>(bridge.log, "[vehicle]\n" + vehicle_params.describe() + "[sim]\n" +
                                                          sim_params.describe());
  node.set_state(msg::PARTICIPANT_RUNNING, "simulating " + world.name);
  spdlog::info("simulating '{}' {} at {} Hz", world.name, bridge.lockstep ? "in lockstep" : "in real time", 1.0 / step);

  const auto start = std::chrono::steady_clock::now();
  uint64_t incomplete = 0;
  std::optional<sim::Crash> crash;
  std::string required_lost;
  const uint64_t last_step = bridge.duration > 0 ? static_cast<uint64_t>(std::llround(bridge.duration / step))
                                                 : std::numeric_limits<uint64_t>::max();
  for (uint64_t k = 0; k < last_step && !node.stopping(); ++k) {
    const double t = simulator.time();
    // Ground truth of time t, then the clock of step k, then the commands answering
    // it. Sensors sample time t inside step() and are published after it: they are
    // delivered with the next step's clock (one step of transport latency).
    if (k % truth_every == 0) {
      auto truth = bridge::to_msg(simulator.truth());
      truth_pub->publish(truth);
    }
    if (!bridge.lockstep) std::this_thread::sleep_until(start + std::chrono::nanoseconds(bridge::to_ns(t)));
    const runtime::LockstepMaster::StepReport report = master.step(k);
    if (report.stopped) break;
    if (!report.complete) ++incomplete;
    if (report.required_lost) {
      for (const auto& name : report.lost) required_lost += (required_lost.empty() ? "" : ", ") + name;
      break;
    }
    if (auto command = motor_commands->latest()) {
      const double age_s = t - 1e-9 * static_cast<double>(command->header().stamp_ns());
      const bool fresh = age_s <= failsafe_params.motor_command_max_age_s;
      if (fresh == failsafe_active) {
        failsafe_active = !fresh;
        if (failsafe_active) {
          failsafe.reset();
          spdlog::warn("at t = {:.3f} s: motor_command {:.3f} s old (limit {:.3f} s): the bridge's failsafe levels and "
                       "descends at {:.2f} m/s", t, age_s, failsafe_params.motor_command_max_age_s,
                       failsafe_params.level.descent_speed);
          node.set_state(msg::PARTICIPANT_DEGRADED, "motor_command stale: the bridge's failsafe levels and descends");
        } else {
          spdlog::info("at t = {:.3f} s: motor_command fresh again: applying it", t);
          node.set_state(msg::PARTICIPANT_RUNNING, "simulating " + world.name);
        }
      }
      if (fresh) {
        const auto& n = command->rotor_speeds();
        simulator.set_rotor_command(Eigen::Vector4d(n[0], n[1], n[2], n[3]));
      } else {
        const sim::PhysicsState& s = simulator.physics().state();
        simulator.set_rotor_command(failsafe.update(s.quad_attitude, s.body_rates, s.quad_velocity.z()));
        ++failsafe_steps;
      }
    }
    const sim::StepOutput out = simulator.step();
    node.set_time_ns(bridge::to_ns(simulator.time()));
    if (out.imu) {
      auto m = bridge::to_msg(*out.imu, t, "body");
      imu_pub->publish(m);
    }
    if (out.cable_imu) {
      auto m = bridge::to_msg(*out.cable_imu, t, "cable");
      cable_imu_pub->publish(m);
    }
    if (out.rotor_speeds) {
      auto m = bridge::to_msg(*out.rotor_speeds, t);
      rotor_pub->publish(m);
    }
    if (out.mocap) {
      auto m = bridge::to_msg(*out.mocap);
      mocap_pub->publish(m);
    }
    if (k % depth_every == 0) {
      const auto& s = simulator.physics().state();
      camera.capture(crashes.world(), s.quad_position, s.quad_attitude, frame);
      msg::PointCloud cloud;
      cloud.header().stamp_ns(bridge::to_ns(simulator.time()));
      cloud.header().frame_id("sensor");
      cloud.sensor_position(bridge::to_msg(frame.sensor_position));
      cloud.sensor_attitude(runtime::quaternion(frame.sensor_attitude.w(), frame.sensor_attitude.x(),
                                                frame.sensor_attitude.y(), frame.sensor_attitude.z()));
      cloud.max_range(static_cast<float>(camera.params().max_range));
      cloud.points_xyz(frame.points_xyz);
      depth_pub->publish(cloud);
    }
    if (log) log->write(simulator.time(), simulator.physics().state(), out.physics.tension);
    crash = crashes.check(simulator.physics());
    if (crash) break;
  }
  if (log) log->close();
  if (crash) {
    const std::string what = "crash at t = " + std::to_string(simulator.time()) + " s: " + crash->body + " touched " +
                             crash->obstacle;
    spdlog::error("{} at ({:.3f}, {:.3f}, {:.3f})", what, crash->point.x(), crash->point.y(), crash->point.z());
    node.set_state(msg::PARTICIPANT_DEGRADED, what);
    return 3;
  }
  std::string lost;
  for (const auto& name : master.lost()) lost += (lost.empty() ? "" : ", ") + name;
  std::printf("sim: %llu steps, %.3f s simulated, %llu incomplete lockstep steps, %llu motor commands rejected, "
              "%llu failsafe steps%s; %s\n",
              static_cast<unsigned long long>(simulator.steps()), simulator.time(),
              static_cast<unsigned long long>(incomplete), static_cast<unsigned long long>(motor_commands->rejected()),
              static_cast<unsigned long long>(failsafe_steps),
              lost.empty() ? "" : (", participants lost: " + lost).c_str(),
              bridge.lockstep ? master.reproducibility().c_str() : "real time");
  if (!required_lost.empty()) {
    const std::string what = "required participant " + required_lost + " is gone; the run stopped at t = " +
                             std::to_string(simulator.time()) + " s, incomplete";
    spdlog::error("{}", what);
    node.set_state(msg::PARTICIPANT_DEGRADED, what);
    return 1;
  }
  return incomplete == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    const int code = run(args);
    return runtime::requested_exit_code() != 0 ? runtime::requested_exit_code() : code;
  } catch (const ConfigError& error) {
    std::fprintf(stderr, "autotrans-sim-bridge: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "autotrans-sim-bridge: %s\n", error.what());
    return 1;
  }
}
