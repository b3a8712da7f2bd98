// `autotrans mission FILE`: flies one mission (mission_file.hpp) with the whole stack,
// every participant its own process over DDS, and writes its report folder.
//
// The runner writes the launch description of the flight into the report folder
// (launch.yaml: simulator bridge, mapper when the map is unknown (checkpointing its map
// to mapper.checkpoint in the folder), planner, estimator, NMPC, INDI) and starts `autotrans launch` on it, with the folder's config/ (a copy of
// the configuration, with the mission's vehicle file) as AUTOTRANS_CONFIG_DIR. It then
// joins the flight itself as the lockstep participant `<vehicle>/mission` (50 Hz): it
// sends the goals in order on `<vehicle>/goal`, detects arrival on `ground_truth`,
// follows the planner's status and trajectories, and records what it saw. Because its
// goals are lockstep samples, a lockstep mission repeats exactly. The mission ends by
// itself: every goal reached, a failure (crash, a participant gone, a goal rejected, a
// planner that does not recover, the time limit), or Ctrl-C. The folder then gets
// report.json, report.md, the plots, flight.csv and the bridge's truth.csv; its path is
// the last line of the output. Exit: 0 success, 1 failure (named), 2 bad input.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/control_reference/reference_sampler.hpp"
#include "autotrans/control_reference/trajectory_schedule.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/shutdown.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "commands.hpp"
#include "flight_report.hpp"
#include "flight_video.hpp"
#include "mission_observer.hpp"
#include "mission_file.hpp"

extern char** environ;

namespace autotrans::cli {

namespace {

namespace fs = std::filesystem;
using runtime::ConfigError;
using runtime::QosProfile;

constexpr auto kStepPeriod = std::chrono::milliseconds(20);  // the runner's lockstep rate, 50 Hz
// A mission whose clock has not moved for this long (wall time) has lost its simulator.
constexpr auto kClockSilence = std::chrono::seconds(90);
constexpr double kTruthRate_hz = 100;      // ground_truth on the bus (the log has every physics step)

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof(text), "%Y%m%d-%H%M%S", std::localtime(&now));
  return text;
}

std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + std::string("\"") + items[i] + "\"";
  return out + "]";
}

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}


// The participants of the flight as a launch description (docs/launch.md).
std::string launch_yaml(const Mission& mission, const runtime::NodeOptions& options, const std::string& dir) {
  const std::string scenario = fs::absolute(mission.scenario_path).string();
  std::vector<std::string> clock{"--clock", "sim"};
  if (mission.lockstep) clock.push_back("--lockstep");
  std::vector<std::string> members{"planner", "state_estimator", "estimator", "nmpc", "indi", "mission"};
  if (mission.map == MapKnowledge::Unknown) members.insert(members.begin(), "mapper");
  std::string names;
  for (const auto& m : members) names += (names.empty() ? "" : ",") + options.vehicle + "/" + m;

  struct Entry {
    std::string name, exec;
    std::vector<std::string> args;
    bool required = true;
    bool respawn = false;  // restarted by the launcher when it dies (mission respawn: on-failure)
  };
  std::vector<Entry> entries;
  auto with_clock = [&](std::vector<std::string> args) {
    args.insert(args.end(), clock.begin(), clock.end());
    return args;
  };
  std::vector<std::string> bridge{"--scenario", scenario, "--duration", number(mission.time_limit_s + 5.0),
                                  "--log", dir + "/truth.csv", "--ground-truth-rate", number(kTruthRate_hz)};
  if (mission.lockstep) bridge.push_back("--lockstep");
  bridge.insert(bridge.end(), {"--participants", names});
  if (mission.seed) bridge.insert(bridge.end(), {"--set", "seed=" + std::to_string(*mission.seed)});
  for (const auto& [key, value] : mission.disturbances) bridge.insert(bridge.end(), {"--set", key + "=" + value});
  std::vector<std::string> planner{"--set", "participant.goal_file=" + dir + "/planner_goal"};
  if (mission.map == MapKnowledge::Known) {
    planner.insert(planner.begin(), {"--scenario", scenario});
  } else {
    const scenario::Bounds& b = mission.scenario.bounds;
    const char* axes[3] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      planner.insert(planner.end(), {"--set", std::string("participant.bounds.min.") + axes[i] + "=" + number(b.min[i])});
      planner.insert(planner.end(), {"--set", std::string("participant.bounds.max.") + axes[i] + "=" + number(b.max[i])});
    }
    // The mapper checkpoints its map in the folder and goes on from it when the launcher
    // starts it again (config/mapper.yaml, checkpoint_file): a respawned mapper whose
    // first full map were empty would make the planner forget every obstacle seen.
    entries.push_back(
        {"mapper", "autotrans-mapper", with_clock({"--set", "checkpoint_file=" + dir + "/mapper.checkpoint"})});
  }
  entries.push_back({"planner", "autotrans-planner", with_clock(planner)});
  entries.push_back({"state_estimator", "autotrans-state-estimator", with_clock({})});
  entries.push_back({"estimator", "autotrans-estimator", with_clock({})});
  entries.push_back({"nmpc", "autotrans-nmpc", with_clock({})});
  entries.push_back({"indi", "autotrans-indi", with_clock({"--set", "mode=indi"})});
  // The simulator is the world, not a participant that may fail and return.
  for (auto& entry : entries) entry.respawn = mission.respawn;
  entries.push_back({"sim", "autotrans-sim-bridge", bridge});
  // The flight's samples, camera frames and the lockstep protocol's own traffic left
  // out (docs/missions.md); `autotrans report flight.mcap` makes the report again from it.
  entries.push_back({"record", "autotrans", {"record", "--out", dir + "/flight.mcap", "--exclude", "depth_points",
                                             "--exclude", "clock", "--exclude", "lockstep/ack",
                                             "--exclude", "lockstep/announce"},
                     false});

  // Real time flies over UDP only: a participant killed while it held one of Fast DDS's
  // shared-memory port mutexes made its peers' next writes throw "Interprocess mutex
  // timeout when locking" and took the simulator bridge down with it (conformance_respawn,
  // SIGKILL of INDI, 2 runs of 2; docs/reliability.md). Lockstep keeps shared memory.
  const std::string transport = mission.lockstep ? "" : ", AUTOTRANS_TRANSPORT: udp";
  std::string out = "# The participants of mission '" + mission.name + "' (written by autotrans mission; " +
                    "fly it again with autotrans launch and a goal on " + options.vehicle + "/goal).\n";
  out += "format: autotrans-launch/1\nvehicle: " + options.vehicle + "\ndomain: " + std::to_string(options.domain_id) +
         "\n";
  // Each participant as its own identity (docs/security.md); the folder's runtime.yaml
  // is a copy and would carry the switch only when it was on there already.
  if (options.security) out += "security: true\nsecurity_dir: \"" + options.security_dir + "\"\n";
  out += "participants:\n";
  for (const auto& entry : entries) {
    out += "  - name: " + entry.name + "\n    exec: " + entry.exec + "\n    args: " + yaml_list(entry.args) +
           "\n    env: {AUTOTRANS_CONFIG_DIR: \"" + dir + "/config\"" + transport + "}\n" +
           (entry.required ? "" : "    required: false\n") +
           // The shortest wait the launcher allows (docs/launch.md), so that the vehicle
           // spends as little time as it can on a failsafe.
           (entry.respawn ? "    respawn: on-failure\n    respawn_delay_s: 0.5\n    max_respawns: 3\n" : "");
  }
  return out;
}

// The configuration the participants read: a copy of `config_dir`'s parameter files with
// the mission's vehicle file as vehicle.yaml.
void write_config(const Mission& mission, const std::string& config_dir, const std::string& target) {
  fs::create_directories(target);
  for (const auto& entry : fs::directory_iterator(config_dir))
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      fs::copy_file(entry.path(), target + "/" + entry.path().filename().string(),
                    fs::copy_options::overwrite_existing);
  fs::copy_file(mission.vehicle_path, target + "/vehicle.yaml", fs::copy_options::overwrite_existing);
}

// `autotrans launch` as a child in its own process group (a Ctrl-C reaches the runner
// only, which then stops the launch once), its output in `log`. It gets SIGINT if the
// runner dies. Started before the runner's DDS node exists, so fork has no threads to mind.
pid_t start_launcher(const std::string& launch_file, const std::string& log) {
  const std::string self = executable_dir() + "/autotrans";
  std::vector<std::string> argv_strings{self, "launch", launch_file, "--status-period", "10"};
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t runner = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start autotrans launch: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGINT);
    if (getppid() != runner) _exit(128 + SIGINT);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

// SIGINT to the launcher (it stops its participants and removes their shared memory),
// SIGKILL to its group if it has not ended within `grace`.
int stop_launcher(pid_t pid, std::chrono::seconds grace) {
  kill(pid, SIGINT);
  const auto end = std::chrono::steady_clock::now() + grace;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    const pid_t got = waitpid(pid, &status, WNOHANG);
    if (got == pid) return exit_code_of(status);
    if (got < 0 && errno == ECHILD) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(-pid, SIGKILL);
  waitpid(pid, &status, 0);
  return exit_code_of(status);
}

// What the participants said when they failed: the simulator's crash report, or the
// launcher's account of a participant that died.
std::string failure_from_launch_log(const std::string& log) {
  std::ifstream in(log);
  std::string crash, died;
  for (std::string line; std::getline(in, line);) {
    if (const auto at = line.find("crash at t = "); at != std::string::npos && crash.empty()) crash = line.substr(at);
    if (const auto at = line.find("required participant "); at != std::string::npos && died.empty())
      died = line.substr(at);
    if (const auto at = line.find("cannot start "); at != std::string::npos && died.empty()) died = line.substr(at);
  }
  if (!crash.empty()) return "crash: " + crash;
  if (!died.empty()) return "a participant died: " + died;
  return "the participants stopped before the mission ended (see launch.log)";
}

// The live runner: the observer fed with the newest samples at each lockstep step, goals
// published on <vehicle>/goal, a progress line.
class MissionRunner {
 public:
  MissionRunner(runtime::Node& node, const Mission& mission, const vehicle::Vehicle& vehicle)
      : node_(node),
        goal_pub_(node.publisher<msg::Goal>(node.ns("goal"), QosProfile::Latched)),
        truth_(node.subscribe<msg::VehicleState>(node.ns("ground_truth"), QosProfile::Sensor)),
        status_(node.subscribe<msg::PlannerStatus>(node.ns("planner_status"), QosProfile::Latched)),
        trajectory_(node.subscribe<msg::Trajectory>(node.ns("trajectory"), QosProfile::Latched)),
        forces_(node.subscribe<msg::ExternalForces>(node.ns("external_forces"), QosProfile::Sensor)),
        observer_(mission, vehicle, [this](size_t, const MissionGoal& goal) { return publish_goal(goal); },
                  [this](const std::string& line) { print_event(line); }),
        goals_(mission.goals.size()),
        wall_start_(std::chrono::steady_clock::now()) {
    if (mission.map == MapKnowledge::Unknown)
      maps_ = node.subscribe<msg::MapUpdate>(node.ns("map"), QosProfile::Latched);
  }

  void step() {
    if (observer_.done()) return;
    const auto truth = truth_->latest();
    const auto status = status_->latest();
    const auto trajectory = trajectory_->latest();
    const auto forces = forces_->latest();
    MissionInputs inputs;
    inputs.truth = truth ? &*truth : nullptr;
    inputs.status = status ? &*status : nullptr;
    inputs.trajectory = trajectory ? &*trajectory : nullptr;
    inputs.forces = forces ? &*forces : nullptr;
    if (maps_)
      if (const auto map = maps_->latest()) inputs.map_version = map->version();
    observer_.step(node_.now_ns(), inputs);
    observer_.set_wall_time(wall_seconds());
    if (observer_.done()) {
      node_.stop();
    } else if (truth) {
      progress(1e-9 * static_cast<double>(node_.now_ns()));
    }
  }

  bool done() const { return observer_.done(); }
  void abort(const std::string& why) {
    observer_.abort(why);
    observer_.set_wall_time(wall_seconds());
  }
  FlightLog log() const { return observer_.log(); }
  void end_progress() {
    if (progress_open_) std::fputs("\n", stdout);
    progress_open_ = false;
    std::fflush(stdout);
  }

 private:
  uint64_t publish_goal(const MissionGoal& goal) {
    msg::Goal sample;
    sample.payload_position().x(goal.payload.x());
    sample.payload_position().y(goal.payload.y());
    sample.payload_position().z(goal.payload.z());
    sample.yaw(goal.yaw);
    goal_pub_->publish(sample);
    return goal_pub_->last_seq();
  }

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }

  void progress(double t) {
    const auto now = std::chrono::steady_clock::now();
    const bool tty = isatty(STDOUT_FILENO);
    if (now < next_progress_) return;
    next_progress_ = now + (tty ? std::chrono::milliseconds(500) : std::chrono::milliseconds(5000));
    const double wall = wall_seconds();
    char line[256];
    std::snprintf(line, sizeof(line), "t %7.2f s  goal %zu/%zu  distance %.2f m  replans %d  real-time x%.1f%s", t,
                  observer_.goal_index() + 1, goals_, observer_.distance(), observer_.replans(),
                  wall > 0 ? t / wall : 0.0, observer_.holding_rejected_goal() ? "  GOAL REJECTED, holding" : "");
    if (tty) {
      std::printf("\r%s\033[K", line);
      progress_open_ = true;
    } else {
      std::printf("%s\n", line);
    }
    std::fflush(stdout);
  }

  void print_event(const std::string& line) {
    end_progress();
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }

  runtime::Node& node_;
  std::shared_ptr<runtime::Publisher<msg::Goal>> goal_pub_;
  std::shared_ptr<runtime::Subscription<msg::VehicleState>> truth_;
  std::shared_ptr<runtime::Subscription<msg::PlannerStatus>> status_;
  std::shared_ptr<runtime::Subscription<msg::Trajectory>> trajectory_;
  std::shared_ptr<runtime::Subscription<msg::ExternalForces>> forces_;
  std::shared_ptr<runtime::Subscription<msg::MapUpdate>> maps_;
  MissionObserver observer_;
  size_t goals_;
  std::chrono::steady_clock::time_point wall_start_, next_progress_{};
  bool progress_open_ = false;
};

}  // namespace

int mission_command(std::vector<std::string> args) {
  std::string out_dir;
  std::vector<std::string> rest;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--out" && i + 1 < args.size()) {
      out_dir = args[++i];
    } else {
      rest.push_back(args[i]);
    }
  }
  auto options = runtime::node_options_from_args("mission", rest, "operator");
  if (rest.size() != 1 || rest[0].rfind("--", 0) == 0)
    throw ConfigError("", 0, rest.empty() ? "FILE" : rest[0], "usage: autotrans mission FILE [--out DIR]");
  const std::string config_dir = runtime::config_dir();
  // Nothing starts unless the whole mission is right.
  const Mission mission = read_mission_file(rest[0], config_dir);
  if (mission.security && !options.security) {
    options.security = true;
    runtime::resolve_security(options, "operator");
  }
  for (const char* exec : {"autotrans-sim-bridge", "autotrans-planner", "autotrans-state-estimator",
                           "autotrans-estimator", "autotrans-nmpc", "autotrans-indi", "autotrans-mapper"}) {
    if (std::string(exec) == "autotrans-mapper" && mission.map == MapKnowledge::Known) continue;
    if (access((executable_dir() + "/" + exec).c_str(), X_OK) != 0)
      throw std::runtime_error(std::string(exec) + " is not built in " + executable_dir() +
                               " (build everything: scripts/setup)");
  }

  if (out_dir.empty()) out_dir = "missions/" + mission.name + "-" + timestamp();
  fs::create_directories(out_dir);
  const std::string dir = fs::absolute(out_dir).lexically_normal().string();
  write_config(mission, config_dir, dir + "/config");
  // A map checkpointed by an earlier flight into this folder is not this flight's: an
  // unknown-map mission starts knowing nothing.
  fs::remove(dir + "/mapper.checkpoint");
  fs::remove(dir + "/mapper.checkpoint.tmp");
  {
    // With absolute paths, so that it reads from the report folder (autotrans report).
    Mission copy = mission;
    copy.scenario_path = fs::absolute(mission.scenario_path).lexically_normal().string();
    copy.vehicle_path = fs::absolute(mission.vehicle_path).lexically_normal().string();
    std::ofstream mission_copy(dir + "/mission.yaml");
    mission_copy << mission_yaml(copy);
  }
  const std::string launch_file = dir + "/launch.yaml";
  {
    std::ofstream out(launch_file);
    out << launch_yaml(mission, options, dir);
    if (!out) throw std::runtime_error("cannot write " + launch_file);
  }
  std::printf("mission '%s': %zu goal(s), %s map, %s; participants' output in %s/launch.log\n",
              mission.name.c_str(), mission.goals.size(), mission.map == MapKnowledge::Known ? "known" : "unknown",
              mission.lockstep ? "lockstep" : "real time", dir.c_str());
  std::fflush(stdout);

  const pid_t launcher = start_launcher(launch_file, dir + "/launch.log");
  std::atomic<bool> launcher_ended{false};
  std::atomic<int> launcher_status{0};
  FlightLog log;
  {
    options.clock = runtime::ClockSource::Sim;
    options.lockstep = mission.lockstep;
    options.log_level = "warn";
    runtime::Node node(options);
    MissionRunner runner(node, mission, mission.vehicle);
    node.every(kStepPeriod, [&] { runner.step(); });
    // The launcher ends early when a required participant dies (a crash ends the bridge).
    // ... and a clock that stops (the bridge gone, or no link to it) ends the mission
    // after kClockSilence of wall time: longer than the bridge waits for lockstep members.
    std::atomic<bool> watching{true};
    std::atomic<bool> clock_stopped{false};
    std::thread watcher([&] {
      int64_t last_time_ns = node.now_ns();
      auto last_progress = std::chrono::steady_clock::now();
      while (watching.load()) {
        int status = 0;
        if (waitpid(launcher, &status, WNOHANG) == launcher) {
          launcher_status = exit_code_of(status);
          launcher_ended = true;
          node.stop();
          return;
        }
        const auto now = std::chrono::steady_clock::now();
        if (const int64_t time_ns = node.now_ns(); time_ns != last_time_ns) {
          last_time_ns = time_ns;
          last_progress = now;
        } else if (now - last_progress > kClockSilence) {
          clock_stopped = true;
          node.stop();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
    node.spin();
    watching = false;
    watcher.join();
    if (!runner.done()) {
      if (launcher_ended) {
        runner.abort(failure_from_launch_log(dir + "/launch.log"));
      } else if (clock_stopped) {
        runner.abort("no clock from the simulator for " +
                     std::to_string(std::chrono::duration_cast<std::chrono::seconds>(kClockSilence).count()) +
                     " s of wall time (" + dir + "/launch.log)");
      } else {
        runner.abort("stopped by a signal");
      }
    }
    runner.end_progress();
    log = runner.log();
    // The participants stop first: were the runner to leave before the bridge, the
    // bridge's last step would wait for it in vain.
    if (!launcher_ended) stop_launcher(launcher, std::chrono::seconds(20));
  }

  // The report, from what the runner saw and the simulator's ground truth.
  std::vector<sim::TruthRow> truth;
  try {
    truth = sim::read_truth_log(dir + "/truth.csv");
  } catch (const std::exception& error) {
    log.events.push_back(std::string("no ground truth for the report: ") + error.what());
  }
  const FlightReport report = write_report_folder(dir, mission, log, truth);
  char summary[256];
  std::snprintf(summary, sizeof(summary), "%s: %d of %d goal(s) reached, %.1f s simulated in %.1f s",
                report.success ? "success" : "failure", report.goals_reached, report.goals_total, report.sim_time_s,
                report.wall_time_s);
  std::printf("%s%s\n", summary, report.success ? "" : (" (" + report.failure + ")").c_str());
  std::printf("%s\n", dir.c_str());
  return report.success ? 0 : 1;
}

}  // namespace autotrans::cli
