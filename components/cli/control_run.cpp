// One closed-loop flight of the figure-eight through the full DDS stack: control_run.hpp.
#include "control_run.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/control_reference/figure_eight.hpp"
#include "autotrans/control_reference/reference_sampler.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/sim/truth_log.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::cli {

using runtime::ConfigError;

const std::vector<Controller>& all_controllers() {
  static const std::vector<Controller> controllers = {
      {"nmpc", "NMPC", false, false},
      {"indi", "w INDI", false, true},
      {"force", "w Force", true, false},
      {"force_indi", "w Force & INDI", true, true},
  };
  return controllers;
}


namespace {

// A participant process; output to a log file. Stopped with SIGINT.
class Process {
 public:
  Process(const std::string& name, std::vector<std::string> argv, const std::string& log) : name_(name) {
    std::vector<char*> pointers;
    for (auto& a : argv) pointers.push_back(a.data());
    pointers.push_back(nullptr);
    std::fflush(nullptr);  // or the child inherits, and prints again, what is buffered
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      std::FILE* out = std::freopen(log.c_str(), "w", stdout);
      if (out) dup2(fileno(stdout), 2);
      execv(pointers[0], pointers.data());
      std::fprintf(stderr, "cannot execute %s\n", pointers[0]);
      _exit(127);
    }
  }
  ~Process() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    done_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // SIGINT, then SIGKILL after timeout_s.
  int stop(double timeout_s) {
    kill(pid_, SIGINT);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid_, SIGKILL);
    return wait();
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  pid_t pid_ = -1;
  bool done_ = false;
};

// The bridge's ground-truth log (sim/truth_log.hpp), positions only.
std::vector<Sample> read_truth(const std::string& path) {
  std::vector<Sample> samples;
  for (const sim::TruthRow& row : sim::read_truth_log(path)) {
    Sample s;
    s.t = row.t;
    s.quad = row.state.quad_position;
    s.payload = row.state.payload_position;
    samples.push_back(s);
  }
  return samples;
}

std::string write_scenario(const std::string& dir, const Eigen::Vector3d& centre) {
  const std::string path = dir + "/figure_eight_scenario.yaml";
  std::ofstream out(path);
  out << "format: autotrans-scenario/1\nname: figure-eight\nbounds:\n  min: [-30.0, -30.0, -5.0]\n"
      << "  max: [30.0, 30.0, 20.0]\nstart:\n  payload: [" << centre.x() << ", " << centre.y() << ", " << centre.z()
      << "]\ngoal:\n  payload: [" << centre.x() << ", " << centre.y() << ", " << centre.z() << "]\n";
  return path;
}

}  // namespace

RunResult run_one(const Condition& condition, const Controller& controller, int seed, const RunOptions& options,
                  const std::string& bin) {
  RunResult result;
  const std::string dir = options.out + "/" + condition.id + "_" + controller.id + "_s" + std::to_string(seed);
  std::system(("mkdir -p '" + dir + "'").c_str());
  control_reference::FigureEightParams eight_params;
  eight_params.max_speed = condition.v_max;
  eight_params.max_acceleration = condition.a_max;
  eight_params.laps = options.laps;
  eight_params.centre = Eigen::Vector3d(0, 0, 1.5);
  const control_reference::FigureEight eight(eight_params);
  const planner::PayloadTrajectory trajectory = eight.trajectory();
  const std::string scenario = write_scenario(dir, eight_params.centre);
  const double duration = options.hover + eight.duration() + 1.0;

  std::vector<std::string> common{"--clock", "sim", "--lockstep", "--log-level", "warn"};
  auto with_sets = [&](std::vector<std::string> argv, const std::string& who, std::vector<std::string> extra) {
    for (const auto& s : options.sets.count(who) ? options.sets.at(who) : std::vector<std::string>{})
      extra.push_back(s);
    for (const auto& s : extra) argv.insert(argv.end(), {"--set", s});
    argv.insert(argv.end(), common.begin(), common.end());
    return argv;
  };
  // Declared before the node, so it outlives the subscription on every return path.
  std::mutex forces_mutex;
  std::vector<ForceSample> forces;
  runtime::NodeOptions node_options;
  node_options.name = "bench_control";
  node_options.log_level = "warn";
  runtime::Node node(node_options);
  auto trajectory_pub = node.publisher<msg::Trajectory>(node.ns("trajectory"), runtime::QosProfile::Latched);
  auto forces_sub = node.subscribe<msg::ExternalForces>(
      node.ns("external_forces"), runtime::QosProfile::Sensor, [&](const msg::ExternalForces& f) {
        const std::lock_guard<std::mutex> lock(forces_mutex);
        forces.push_back({static_cast<double>(f.header().stamp_ns()) * 1e-9,
                                 {f.force_quad().x(), f.force_quad().y(), f.force_quad().z()},
                                 {f.force_payload().x(), f.force_payload().y(), f.force_payload().z()}});
      });
  planner::TrajectoryFile reference;
  reference.backend = "figure_eight";
  reference.trajectory = trajectory;
  msg::Trajectory message =
      trajectory_message::to_message(reference, static_cast<int64_t>(std::llround(options.hover * 1e9)));
  message.scenario("figure-eight " + condition.id);
  trajectory_pub->publish(message);

  std::vector<std::unique_ptr<Process>> participants;
  std::string names = "uav0/state_estimator,uav0/nmpc,uav0/indi";
  participants.push_back(std::make_unique<Process>(
      "state_estimator", with_sets({bin + "/autotrans-state-estimator"}, "state_estimator", {}),
      dir + "/state_estimator.log"));
  if (controller.force) {
    participants.push_back(std::make_unique<Process>(
        "estimator", with_sets({bin + "/autotrans-estimator"}, "estimator", {}), dir + "/estimator.log"));
    names += ",uav0/estimator";
  }
  participants.push_back(std::make_unique<Process>(
      "nmpc",
      with_sets({bin + "/autotrans-nmpc"}, "nmpc",
                {std::string("use_external_forces=") + (controller.force ? "true" : "false")}),
      dir + "/nmpc.log"));
  participants.push_back(std::make_unique<Process>(
      "indi", with_sets({bin + "/autotrans-indi"}, "indi", {std::string("mode=") + (controller.indi ? "indi" : "plain")}),
      dir + "/indi.log"));
  if (!trajectory_pub->wait_for_matched(1, std::chrono::seconds(30)) || !trajectory_pub->flush(std::chrono::seconds(10))) {
    result.failure = "the NMPC did not receive the trajectory";
    return result;
  }
  std::vector<std::string> bridge_argv{bin + "/autotrans-sim-bridge", "--scenario", scenario, "--duration",
                                       std::to_string(duration), "--lockstep", "--participants", names,
                                       "--log", dir + "/truth.csv", "--ground-truth-rate", "100",
                                       "--log-level", "warn"};
  std::vector<std::string> sim_sets = condition.sim_sets;
  sim_sets.push_back("seed=" + std::to_string(seed));
  for (const auto& s : options.sets.count("sim") ? options.sets.at("sim") : std::vector<std::string>{})
    sim_sets.push_back(s);
  for (const auto& s : sim_sets) bridge_argv.insert(bridge_argv.end(), {"--set", s});
  Process bridge("sim", bridge_argv, dir + "/sim.log");
  const int bridge_status = bridge.wait();
  forces_sub->close();
  result.forces = std::move(forces);
  std::string participant_failures;
  for (auto& p : participants) {
    const int status = p->stop(10.0);
    if (status != 0) participant_failures += " " + p->name() + " exited " + std::to_string(status);
  }
  if (bridge_status != 0) {
    result.crashed = bridge_status == 3;
    result.failure = "sim exited " + std::to_string(bridge_status) + (bridge_status == 3 ? " (crash)" : "") +
                     participant_failures + " (see " + dir + "/sim.log)";
    return result;
  }
  if (!participant_failures.empty()) {
    result.failure = participant_failures;
    return result;
  }
  // Errors over the figure-eight, trajectory time tau in [0, T] (with ramps) and in
  // [T_r, T - T_r] (full speed, ramps left out).
  const control_reference::ReferenceSampler sampler(
      control_config::model_of(vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml")));
  double quad_sum[2] = {0, 0}, payload_sum[2] = {0, 0}, offset_sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (Sample s : read_truth(dir + "/truth.csv")) {
    const double tau = s.t - options.hover;
    if (tau < 0 || tau > eight.duration()) continue;
    const nmpc::ReferencePoint ref = sampler.at(trajectory, 0.0, tau);
    s.quad_ref = ref.state.segment<3>(nmpc::index::kQuadPosition);
    s.payload_ref = ref.state.segment<3>(nmpc::index::kPayloadPosition);
    const double eq = 100 * (s.quad - s.quad_ref).norm(), el = 100 * (s.payload - s.payload_ref).norm();
    const double offset = 100 * ((s.quad - s.payload) - (s.quad_ref - s.payload_ref)).norm();
    const bool full_speed = tau >= eight.ramp_time() && tau <= eight.duration() - eight.ramp_time();
    for (int w : {kWithRamps, kFullSpeed}) {
      if (w == kFullSpeed && !full_speed) continue;
      quad_sum[w] += eq * eq;
      payload_sum[w] += el * el;
      offset_sum[w] += offset * offset;
      ++count[w];
      result.errors[w].quad_max = std::max(result.errors[w].quad_max, eq);
      result.errors[w].payload_max = std::max(result.errors[w].payload_max, el);
    }
    result.samples.push_back(s);
  }
  if (count[kFullSpeed] == 0) {
    result.failure = "no ground truth over the figure-eight";
    return result;
  }
  for (int w : {kWithRamps, kFullSpeed}) {
    result.errors[w].quad_rmse = std::sqrt(quad_sum[w] / count[w]);
    result.errors[w].payload_rmse = std::sqrt(payload_sum[w] / count[w]);
    result.errors[w].offset_floor = std::sqrt(offset_sum[w] / count[w]);
  }
  for (const std::string& set : sim_sets)
    if (set.rfind("added_mass_time=", 0) == 0) result.hook_time = std::stod(set.substr(16));
  result.ok = true;
  return result;
}


std::vector<int> parse_seeds(const std::string& list) {
  std::vector<int> seeds;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) {
    char* end = nullptr;
    const long seed = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || seed < 1) throw ConfigError("", 0, "--seeds", "'" + item + "' is not a seed >= 1");
    seeds.push_back(static_cast<int>(seed));
  }
  if (seeds.empty()) throw ConfigError("", 0, "--seeds", "no seed given");
  return seeds;
}

void add_set(RunOptions& options, const std::string& assignment) {
  std::string who = "sim", rest = assignment;
  for (const char* prefix : {"sim.", "nmpc.", "indi.", "estimator.", "state_estimator."})
    if (assignment.rfind(prefix, 0) == 0)
      who = std::string(prefix, std::strlen(prefix) - 1), rest = assignment.substr(std::strlen(prefix));
  options.sets[who].push_back(rest);
}

}  // namespace autotrans::cli
