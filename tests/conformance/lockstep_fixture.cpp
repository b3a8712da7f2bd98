// Three real participants for the lockstep conformance test, in one binary:
//
//   plant       the clock master: integrates a point mass (semi-implicit Euler at
//               1 kHz) under gravity, driven by the controller's thrust vector,
//               publishes `state` every step and logs every step bit-exactly (%a).
//   filter      every 4 ms: first-order low-pass of the measured velocity, published
//               as `external_forces` (force_quad = -drag * filtered velocity).
//   controller  every 10 ms: PD to a target position using state and the filter's
//               output, published as `rate_thrust_command` (thrust along body z,
//               x/y force carried in body_rates for this fixture's point mass).
//
// The chain plant -> filter -> controller -> plant crosses three processes, so the
// log is only reproducible if every step waits for exactly the right samples.
//
//   stall       (wall clock) a 100 ms task whose run number --at blocks for --seconds:
//               the main loop stops making progress while the heartbeat thread runs.
//   latecomer   a lockstep participant with a 10 ms task, started during a run: prints
//               the simulated time of its first task and how many ran.
//   bogus_ack   a stranger: one StepAck in the filter's name for step 10^9, claiming
//               sample 10^12 on <vehicle>/external_forces, then exits.
//   outsider    a writer outside lockstep: one goal (--x --y --z) for the controller,
//               which then steers to it instead of (1, -0.5, 1).
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "autotrans/runtime/lockstep.hpp"
#include "autotrans/runtime/message_helpers.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans;
using runtime::Node;
using runtime::QosProfile;
using runtime::vector3;

namespace {

constexpr double kMass = 1.433;
constexpr double kGravity = 9.81;
constexpr double kStep = 0.001;

std::string option(std::vector<std::string>& args, const std::string& flag, const std::string& fallback) {
  for (size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == flag) {
      std::string value = args[i + 1];
      args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
      return value;
    }
  return fallback;
}

int run_plant(std::vector<std::string> args) {
  const long steps = std::stol(option(args, "--steps", "3000"));
  const std::string log_path = option(args, "--log", "plant.csv");
  const bool realtime = option(args, "--realtime", "false") == "true";
  const std::string optional = option(args, "--optional", "");  // a member that may leave: filter or controller
  const long pause_at = std::stol(option(args, "--pause-at", "-1"));  // after this step, wait --pause-s (wall)
  const double pause_s = std::stod(option(args, "--pause-s", "0"));
  auto options = runtime::node_options_from_args("plant", args);
  options.clock = runtime::ClockSource::Master;
  options.lockstep = !realtime;  // the master's endpoints use the lockstep QoS too
  Node node(options);
  auto state_publisher = node.publisher<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto command = node.subscribe<msg::RateThrustCommand>(node.ns("rate_thrust_command"), QosProfile::Setpoint);
  std::vector<std::string> required;
  for (const std::string name : {"filter", "controller"})
    if (name != optional) required.push_back(node.vehicle() + "/" + name);
  runtime::LockstepMaster master(node, std::chrono::milliseconds(1), !realtime, required, std::chrono::seconds(10),
                                 std::chrono::seconds(3));
  if (!realtime && !master.wait_for_participants(std::chrono::seconds(30))) {
    std::fprintf(stderr, "plant: participants missing\n");
    return 1;
  }
  if (realtime) {
    // Give the followers time to discover the clock; nobody waits after this.
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  FILE* log = std::fopen(log_path.c_str(), "w");
  if (!log) return 1;
  double position[3] = {0, 0, 0}, velocity[3] = {0, 0, 0};
  long incomplete = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps && !node.stopping(); ++k) {
    msg::VehicleState state;
    state.header().stamp_ns(k * 1000000);
    state.quad_position(vector3(position[0], position[1], position[2]));
    state.quad_velocity(vector3(velocity[0], velocity[1], velocity[2]));
    state.payload_position(vector3(position[0], position[1], position[2] - 0.668));
    state.quad_attitude().w(1.0);
    state.cable_direction().z(-1.0);
    state_publisher->publish(state);
    if (realtime) std::this_thread::sleep_until(start + std::chrono::milliseconds(k));
    const auto report = master.step(static_cast<uint64_t>(k));
    if (k == pause_at) {
      std::printf("plant: pausing after step %ld for %.1f s\n", k, pause_s);
      std::fflush(stdout);
      std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
    }
    if (!report.complete) ++incomplete;
    if (report.required_lost) {
      std::fprintf(stderr, "plant: step %ld: required participant %s is gone; run incomplete\n", k,
                   report.lost.front().c_str());
      std::fclose(log);
      return 1;
    }
    double force[3] = {0, 0, 0};
    if (auto c = command->latest()) force[0] = c->body_rates().x(), force[1] = c->body_rates().y(),
                                    force[2] = c->collective_thrust();
    for (int axis = 0; axis < 3; ++axis) {
      const double acceleration = force[axis] / kMass - (axis == 2 ? kGravity : 0.0);
      velocity[axis] += kStep * acceleration;
      position[axis] += kStep * velocity[axis];
    }
    std::fprintf(log, "%ld,%a,%a,%a,%a,%a,%a,%a,%a,%a\n", k, position[0], position[1], position[2], velocity[0],
                 velocity[1], velocity[2], force[0], force[1], force[2]);
  }
  std::fclose(log);
  std::string lost;
  for (const auto& name : master.lost()) lost += " " + name;
  std::printf("plant: %ld steps, %ld incomplete, final position %.4f %.4f %.4f%s%s; %s\n", steps, incomplete,
              position[0], position[1], position[2], lost.empty() ? "" : ", lost:", lost.c_str(),
              realtime ? "real time" : master.reproducibility().c_str());
  return incomplete == 0 || realtime ? 0 : 1;
}

int run_filter(std::vector<std::string> args) {
  auto options = runtime::node_options_from_args("filter", args);
  Node node(options);
  auto state = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto forces = node.publisher<msg::ExternalForces>(node.ns("external_forces"), QosProfile::Sensor);
  double filtered[3] = {0, 0, 0};
  node.every(std::chrono::milliseconds(4), [&] {
    auto s = state->latest();
    if (!s) return;
    const double v[3] = {s->quad_velocity().x(), s->quad_velocity().y(), s->quad_velocity().z()};
    for (int i = 0; i < 3; ++i) filtered[i] += 0.3 * (v[i] - filtered[i]);
    msg::ExternalForces out;
    out.header().stamp_ns(node.now_ns());
    out.force_quad(vector3(-0.8 * filtered[0], -0.8 * filtered[1], -0.8 * filtered[2]));
    forces->publish(out);
  });
  node.spin();
  return 0;
}

int run_controller(std::vector<std::string> args) {
  // Before its first read, wait this long (wall): every sample of the step has arrived.
  const double first_read_delay_s = std::stod(option(args, "--first-read-delay-s", "0"));
  auto options = runtime::node_options_from_args("controller", args);
  Node node(options);
  auto state = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto damping = node.subscribe<msg::ExternalForces>(node.ns("external_forces"), QosProfile::Sensor);
  auto goal = node.subscribe<msg::Goal>(node.ns("goal"), QosProfile::Latched);
  auto command = node.publisher<msg::RateThrustCommand>(node.ns("rate_thrust_command"), QosProfile::Setpoint);
  double target[3] = {1.0, -0.5, 1.0};
  bool first = true, forces_seen = false, goal_seen = false;
  node.every(std::chrono::milliseconds(10), [&] {
    if (first && first_read_delay_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(first_read_delay_s));
    first = false;
    if (auto g = goal->latest()) {
      if (!goal_seen)
        std::printf("controller: goal first seen at t = %lld ms\n", static_cast<long long>(node.now_ns() / 1000000));
      goal_seen = true;
      target[0] = g->payload_position().x(), target[1] = g->payload_position().y(), target[2] = g->payload_position().z();
    }
    auto s = state->latest();
    if (!s) return;
    const double p[3] = {s->quad_position().x(), s->quad_position().y(), s->quad_position().z()};
    double d[3] = {0, 0, 0};
    if (auto f = damping->latest()) {
      if (!forces_seen)
        std::printf("controller: external_forces first seen at t = %lld ms (stamped %lld ms)\n",
                    static_cast<long long>(node.now_ns() / 1000000),
                    static_cast<long long>(f->header().stamp_ns() / 1000000));
      std::fflush(stdout);
      forces_seen = true;
      d[0] = f->force_quad().x(), d[1] = f->force_quad().y(), d[2] = f->force_quad().z();
    }
    double force[3];
    for (int i = 0; i < 3; ++i) force[i] = kMass * 4.0 * (target[i] - p[i]) + 4.0 * d[i];
    force[2] += kMass * kGravity;
    msg::RateThrustCommand out;
    out.header().stamp_ns(node.now_ns());
    out.collective_thrust(std::max(0.0, force[2]));
    out.body_rates(vector3(force[0], force[1], 0.0));
    command->publish(out);
  });
  node.spin();
  return 0;
}

// motors: every 2 ms, holds the payload's height from the simulator bridge's
// `ground_truth` (a test fixture, not a controller) with a PD on collective thrust
// (equal rotor speeds, no attitude control:
// for runs without mount offset), published as `motor_command`.
int run_motors(std::vector<std::string> args) {
  const double target_z = std::stod(option(args, "--target-z", "1.2"));
  auto options = runtime::node_options_from_args("motors", args);
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  Node node(options);
  auto state = node.subscribe<msg::VehicleState>(node.ns("ground_truth"), QosProfile::Sensor);
  auto motors = node.publisher<msg::MotorCommand>(node.ns("motor_command"), QosProfile::Setpoint);
  const double mass = vehicle.quad_mass + vehicle.payload_mass;
  node.every(std::chrono::milliseconds(2), [&] {
    auto s = state->latest();
    if (!s) return;
    const double thrust = mass * (vehicle.gravity + 6.0 * (target_z - s->payload_position().z()) -
                                  4.0 * s->payload_velocity().z());
    const double speed = std::sqrt(std::max(0.0, thrust) / (4 * vehicle.rotor.thrust_coefficient));
    msg::MotorCommand command;
    command.header().stamp_ns(node.now_ns());
    command.rotor_speeds({speed, speed, speed, speed});
    motors->publish(command);
  });
  node.spin();
  return 0;
}

// A participant whose task blocks once (the watchdog test, tests/conformance/watchdog.sh).
int run_stall(std::vector<std::string> args) {
  const int at = std::stoi(option(args, "--at", "10"));
  const double seconds = std::stod(option(args, "--seconds", "4"));
  auto options = runtime::node_options_from_args("stall", args);
  Node node(options);
  int runs = 0;
  node.every(std::chrono::milliseconds(100), [&] {
    if (++runs != at) return;
    std::printf("stalling for %.1f s\n", seconds);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    std::printf("moving again\n");
    std::fflush(stdout);
  });
  node.spin();
  return 0;
}

// A participant that joins a running simulation (tests/conformance/lockstep_late_join.sh).
int run_latecomer(std::vector<std::string> args) {
  auto options = runtime::node_options_from_args("latecomer", args);
  Node node(options);
  int64_t first_ns = -1;
  long runs = 0;
  node.every(std::chrono::milliseconds(10), [&] {
    if (first_ns < 0) {
      first_ns = node.now_ns();
      std::printf("latecomer: first task at t = %lld ms\n", static_cast<long long>(first_ns / 1000000));
      std::fflush(stdout);
    }
    ++runs;
  });
  node.spin();
  std::printf("latecomer: %ld tasks\n", runs);
  return 0;
}

// A writer outside lockstep (tests/conformance/lockstep_outsider.sh): one goal on
// <vehicle>/goal with the lockstep QoS, kept until every reader has it, then exits.
int run_outsider(std::vector<std::string> args) {
  const double x = std::stod(option(args, "--x", "2")), y = std::stod(option(args, "--y", "0")),
               z = std::stod(option(args, "--z", "1"));
  const size_t readers = std::stoul(option(args, "--readers", "1"));
  auto options = runtime::node_options_from_args("outsider", args);
  options.clock = runtime::ClockSource::Wall;
  options.lockstep = true;  // the lockstep QoS (reliable, transient local), not a member: no task, no spin
  Node node(options);
  auto goal_publisher = node.publisher<msg::Goal>(node.ns("goal"), QosProfile::Latched);
  if (!goal_publisher->wait_for_matched(readers, std::chrono::seconds(30))) return 1;
  msg::Goal goal;
  goal.payload_position(vector3(x, y, z));
  if (!goal_publisher->publish(goal) || !goal_publisher->flush(std::chrono::seconds(10))) return 1;
  std::printf("outsider: goal sent\n");
  return 0;
}

// A stranger's acknowledgement (tests/conformance/lockstep_bogus_ack.sh).
int run_bogus_ack(std::vector<std::string> args) {
  auto options = runtime::node_options_from_args("stranger", args);
  options.clock = runtime::ClockSource::Sim;
  options.lockstep = true;  // the lockstep QoS, so that the master's reader matches
  Node node(options);
  auto ack_publisher = node.publisher<msg::StepAck>("lockstep/ack", QosProfile::Lockstep);
  if (!ack_publisher->wait_for_matched(1, std::chrono::seconds(10))) {
    std::printf("bogus acknowledgement not sent: no reader of lockstep/ack matched within 10 s\n");
    return 1;
  }
  msg::StepAck ack;
  ack.participant(node.vehicle() + "/filter");
  ack.step(1000000000);
  msg::PublishedSample claimed;
  claimed.topic(node.ns("external_forces"));
  claimed.seq(1000000000000);
  ack.published().push_back(claimed);
  if (!ack_publisher->publish(ack)) {
    std::printf("bogus acknowledgement not sent: publish failed\n");
    return 1;
  }
  if (!ack_publisher->flush(std::chrono::seconds(5))) {
    std::printf("bogus acknowledgement sent but not acknowledged within 5 s\n");
    return 1;
  }
  std::printf("bogus acknowledgement sent\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fprintf(stderr, "usage: lockstep_fixture plant|filter|controller [options]\n");
    return 2;
  }
  const std::string role = args[0];
  args.erase(args.begin());
  try {
    if (role == "plant") return run_plant(args);
    if (role == "filter") return run_filter(args);
    if (role == "controller") return run_controller(args);
    if (role == "motors") return run_motors(args);
    if (role == "stall") return run_stall(args);
    if (role == "bogus_ack") return run_bogus_ack(args);
    if (role == "outsider") return run_outsider(args);
    if (role == "latecomer") return run_latecomer(args);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "lockstep_fixture %s: %s\n", role.c_str(), error.what());
    return 2;
  }
  return 2;
}
