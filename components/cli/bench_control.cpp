// `autotrans bench control`: the control ablation of AutoTrans (Table II) through the
// full DDS stack. For every condition x controller x seed it starts, as separate
// processes, autotrans-state-estimator (the state from motion capture and the IMUs),
// autotrans-estimator (controllers with force), autotrans-nmpc,
// autotrans-indi (mode indi, or plain: the baseline rate PID) and autotrans-sim-bridge
// (lockstep clock master, simulator seed = the run's seed, ground truth logged),
// publishes the figure-eight (control_reference/figure_eight.hpp) on <vehicle>/trajectory
// to start after `--hover` seconds, and afterwards compares the logged ground truth
// with the reference: quadrotor and payload position error |x - x_ref| (reference from
// the flatness map), RMSE and MAX in cm, over two windows: the whole figure-eight with
// its ramps in and out, and its full-speed part only (ramps left out). Prints and
// writes the tables in the paper's layout (mean over seeds, with the spread),
// results.csv (every run), and the paper's two figures: weight200.png (XY and Z
// tracking errors of both bodies with +200 g, NMPC against NMPC w Force & INDI) and
// hook50.png (the estimated external force when 50 g is hooked on in flight).
//
//   autotrans bench control [--conditions a,b,..] [--controllers a,b,..] [--seeds 1,2,3]
//                           [--out DIR] [--hover S] [--laps N]
//                           [--set [sim.|nmpc.|indi.|estimator.|state_estimator.]key=value ...]
// conditions: speed1.5 speed2.5 speed4.0 speed5.9 weight50 weight200 wind4.5 wind9 hook50
// controllers: nmpc indi force force_indi.  --set without a prefix goes to the simulator.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/control_reference/figure_eight.hpp"
#include "autotrans/control_reference/reference_sampler.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/sim/truth_log.hpp"
#include "autotrans/trajectory_message/trajectory_message.hpp"
#include "autotrans/vehicle/vehicle.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "plot_series.hpp"

namespace autotrans::cli {

namespace {

using runtime::ConfigError;

struct Condition {
  std::string id, label;
  double v_max, a_max;
  std::vector<std::string> sim_sets;
};

const std::vector<Condition>& all_conditions() {
  static const std::vector<Condition> conditions = {
      {"speed1.5", "None", 1.5, 2.1, {}},
      {"speed2.5", "None", 2.5, 3.7, {}},
      {"speed4.0", "None", 4.0, 5.7, {}},
      {"speed5.9", "None", 5.9, 9.0, {}},
      {"weight50", "Weight +50g", 4.0, 5.7, {"added_mass=0.05"}},
      {"weight200", "Weight +200g", 4.0, 5.7, {"added_mass=0.2"}},
      // A fan's jet (docs/simulator.md, "Fan wind"): 15 % turbulence, 1 m length scale.
      {"wind4.5", "Wind 4.5m/s", 4.0, 5.7, {"wind.mean_x=4.5", "wind.gust_sigma=0.675", "wind.gust_length=1.0"}},
      {"wind9", "Wind 9m/s", 4.0, 5.7, {"wind.mean_x=9", "wind.gust_sigma=1.35", "wind.gust_length=1.0"}},
      // Not a Table II row: the paper's force-estimation figure, 50 g hooked on 5 s into
      // the slowest figure-eight (after the default 3 s hover).
      {"hook50", "Hook +50g in flight", 1.5, 2.1, {"added_mass=0.05", "added_mass_time=8"}},
  };
  return conditions;
}

struct Controller {
  std::string id, label;
  bool force, indi;
};

const std::vector<Controller>& all_controllers() {
  static const std::vector<Controller> controllers = {
      {"nmpc", "NMPC", false, false},
      {"indi", "w INDI", false, true},
      {"force", "w Force", true, false},
      {"force_indi", "w Force & INDI", true, true},
  };
  return controllers;
}

template <class T>
std::vector<T> select(const std::vector<T>& all, const std::string& list, const std::string& flag) {
  if (list.empty()) return all;
  std::vector<T> chosen;
  std::stringstream stream(list);
  for (std::string id; std::getline(stream, id, ',');) {
    bool found = false;
    for (const auto& item : all)
      if (item.id == id) chosen.push_back(item), found = true;
    if (!found) throw ConfigError("", 0, flag, "unknown entry '" + id + "'");
  }
  return chosen;
}

// A participant process; output to a log file. Stopped with SIGINT.
class Process {
 public:
  Process(const std::string& name, std::vector<std::string> argv, const std::string& log) : name_(name) {
    std::vector<char*> pointers;
    for (auto& a : argv) pointers.push_back(a.data());
    pointers.push_back(nullptr);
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

struct Sample {
  double t = 0;
  Eigen::Vector3d quad = Eigen::Vector3d::Zero(), payload = Eigen::Vector3d::Zero();
  Eigen::Vector3d quad_ref = Eigen::Vector3d::Zero(), payload_ref = Eigen::Vector3d::Zero();
};

// The estimator's output as the bench heard it (sim time).
struct ForceSample {
  double t = 0;
  Eigen::Vector3d quad = Eigen::Vector3d::Zero(), payload = Eigen::Vector3d::Zero();
};

// RMSE and MAX of the position errors over one window, cm.
struct Errors {
  double quad_rmse = 0, quad_max = 0, payload_rmse = 0, payload_max = 0;
};

// The two error windows: the whole figure-eight (ramps in) and its full-speed part.
enum Window { kWithRamps = 0, kFullSpeed = 1 };
constexpr const char* kWindowNames[] = {"with ramps", "full speed"};

struct RunResult {
  bool ok = false;
  std::string failure;
  Errors errors[2];  // by Window
  std::vector<Sample> samples;
  std::vector<ForceSample> forces;
  double hook_time = -1;  // s of sim time the weight was hooked on (hook50)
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

struct BenchOptions {
  std::string out = "bench_control";
  double hover = 3.0, laps = 1.0;
  std::vector<int> seeds{1, 2, 3};
  std::map<std::string, std::vector<std::string>> sets;  // by process: sim, nmpc, indi, estimator, state_estimator
};

RunResult run_one(const Condition& condition, const Controller& controller, int seed, const BenchOptions& options,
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
  double quad_sum[2] = {0, 0}, payload_sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (Sample s : read_truth(dir + "/truth.csv")) {
    const double tau = s.t - options.hover;
    if (tau < 0 || tau > eight.duration()) continue;
    const nmpc::ReferencePoint ref = sampler.at(trajectory, 0.0, tau);
    s.quad_ref = ref.state.segment<3>(nmpc::index::kQuadPosition);
    s.payload_ref = ref.state.segment<3>(nmpc::index::kPayloadPosition);
    const double eq = 100 * (s.quad - s.quad_ref).norm(), el = 100 * (s.payload - s.payload_ref).norm();
    const bool full_speed = tau >= eight.ramp_time() && tau <= eight.duration() - eight.ramp_time();
    for (int w : {kWithRamps, kFullSpeed}) {
      if (w == kFullSpeed && !full_speed) continue;
      quad_sum[w] += eq * eq;
      payload_sum[w] += el * el;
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
  }
  for (const std::string& set : sim_sets)
    if (set.rfind("added_mass_time=", 0) == 0) result.hook_time = std::stod(set.substr(16));
  result.ok = true;
  return result;
}

// Mean and sample standard deviation over the seeds of one condition x controller.
struct Spread {
  double mean = 0, sd = 0;
};

Spread spread(const std::vector<double>& values) {
  Spread out;
  for (double v : values) out.mean += v / static_cast<double>(values.size());
  if (values.size() > 1) {
    double sum = 0;
    for (double v : values) sum += (v - out.mean) * (v - out.mean);
    out.sd = std::sqrt(sum / static_cast<double>(values.size() - 1));
  }
  return out;
}

// "RMSE/MAX +-sd(RMSE)" over the runs (cm), "fail k/n" when any run failed, "-" when none.
std::string cell(const std::vector<const RunResult*>& runs, Window window, bool quad) {
  if (runs.empty()) return "-";
  std::vector<double> rmse, max;
  for (const RunResult* r : runs) {
    if (!r->ok) continue;
    const Errors& e = r->errors[window];
    rmse.push_back(quad ? e.quad_rmse : e.payload_rmse);
    max.push_back(quad ? e.quad_max : e.payload_max);
  }
  char text[64];
  if (rmse.size() < runs.size()) {
    std::snprintf(text, sizeof text, "fail %zu/%zu", runs.size() - rmse.size(), runs.size());
    return text;
  }
  const Spread r = spread(rmse), m = spread(max);
  if (runs.size() > 1)
    std::snprintf(text, sizeof text, "%.1f/%.1f ±%.1f", r.mean, m.mean, r.sd);
  else
    std::snprintf(text, sizeof text, "%.1f/%.1f", r.mean, m.mean);
  return text;
}

const cv::Scalar kControllerColours[] = {{200, 0, 0}, {0, 150, 0}, {0, 0, 220}, {180, 0, 180}};

// weight200.png, the paper's tracking figure with +200 g: the quadrotor's error in the
// X-Y plane, and the payload's and the quadrotor's error along Z, over time, one curve
// per controller (one seed).
void plot_tracking(const std::string& path, const std::vector<std::pair<std::string, const RunResult*>>& runs) {
  const int width = 1200, panel = 300;
  cv::Mat image(3 * panel, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<Curve> xy, payload_z, quad_z;
  double t0 = 1e18, t1 = -1e18;
  for (size_t c = 0; c < runs.size(); ++c) {
    const cv::Scalar colour = kControllerColours[c % 4];
    Curve a{runs[c].first, colour, {}}, b = a, d = a;
    for (const Sample& s : runs[c].second->samples) {
      a.points.emplace_back(s.t, 100 * (s.quad - s.quad_ref).head<2>().norm());
      b.points.emplace_back(s.t, 100 * (s.payload.z() - s.payload_ref.z()));
      d.points.emplace_back(s.t, 100 * (s.quad.z() - s.quad_ref.z()));
      t0 = std::min(t0, s.t), t1 = std::max(t1, s.t);
    }
    xy.push_back(a), payload_z.push_back(b), quad_z.push_back(d);
  }
  draw_series(image, {0, 0, width, panel}, "(a) quadrotor error in the X-Y plane, +200 g, over sim time [s]", "cm", xy,
              t0, t1);
  draw_series(image, {0, panel, width, panel}, "(b) payload error along Z (flown - reference)", "cm", payload_z, t0, t1);
  draw_series(image, {0, 2 * panel, width, panel}, "(c) quadrotor error along Z (flown - reference)", "cm", quad_z, t0,
              t1);
  cv::imwrite(path, image);
}

// hook50.png, the paper's force-estimation figure: the estimated external force on the
// quadrotor f_Q (x, y, z) and the added weight -m g as truth, over time, one panel
// per controller with force estimation. The weight hangs on the payload; the
// estimator's payload force is orthogonal to the cable, so the weight appears in f_Q.
void plot_hook(const std::string& path, const std::vector<std::pair<std::string, const RunResult*>>& runs,
               double added_mass, double gravity) {
  const int width = 1200, panel = 320;
  cv::Mat image(static_cast<int>(runs.size()) * panel, width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t c = 0; c < runs.size(); ++c) {
    const RunResult& r = *runs[c].second;
    if (r.forces.empty()) continue;
    Curve x{"f_Q x", {200, 0, 0}, {}}, y{"f_Q y", {0, 150, 0}, {}}, z{"f_Q z", {0, 0, 220}, {}};
    Curve truth{"truth z", {0, 0, 0}, {}};
    const double t0 = r.forces.front().t, t1 = r.forces.back().t;
    for (const ForceSample& f : r.forces) {
      x.points.emplace_back(f.t, f.quad.x());
      y.points.emplace_back(f.t, f.quad.y());
      z.points.emplace_back(f.t, f.quad.z());
    }
    truth.points = {{t0, 0.0}, {r.hook_time, 0.0}, {r.hook_time, -added_mass * gravity}, {t1, -added_mass * gravity}};
    draw_series(image, {0, static_cast<int>(c) * panel, width, panel},
                runs[c].first + ": estimated f_Q, 50 g hooked on in flight; time [s]", "N", {x, y, z, truth}, t0,
                t1);
  }
  cv::imwrite(path, image);
}

}  // namespace

constexpr const char* kControlUsage = R"(usage: autotrans bench control [options]   (run inside tests/isolated.sh or on a quiet domain)
  --conditions LIST    comma-separated: speed1.5,speed2.5,speed4.0,speed5.9,weight50,weight200,wind4.5,wind9
                       (the rows of the paper's Table II) and hook50 (50 g hooked on in flight:
                       the force-estimation figure); default all
  --controllers LIST   comma-separated: nmpc,indi,force,force_indi (default all four)
  --seeds LIST         simulator seeds, every row runs on each (default 1,2,3)
  --out DIR            results.csv, results.md, weight200.png, hook50.png (default bench_control)
  --hover S            hover before the figure-eight, s (default 3)
  --laps N             laps of the figure-eight (default 1)
  --set [sim.|nmpc.|indi.|estimator.|state_estimator.]key=value
                       override a simulator or controller parameter (no prefix: simulator)
)";

int bench_control(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::fputs(kControlUsage, stdout);
    return 0;
  }
  BenchOptions options;
  const auto conditions = select(all_conditions(), take_option(args, "--conditions"), "--conditions");
  const auto controllers = select(all_controllers(), take_option(args, "--controllers"), "--controllers");
  if (auto out = take_option(args, "--out"); !out.empty()) options.out = out;
  if (auto list = take_option(args, "--seeds"); !list.empty()) {
    options.seeds.clear();
    std::stringstream stream(list);
    for (std::string item; std::getline(stream, item, ',');) {
      char* end = nullptr;
      const long seed = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || seed < 1) throw ConfigError("", 0, "--seeds", "'" + item + "' is not a seed >= 1");
      options.seeds.push_back(static_cast<int>(seed));
    }
  }
  options.hover = take_number(args, "--hover", 3.0);
  options.laps = take_number(args, "--laps", 1.0);
  for (const auto& s : take_all(args, "--set")) {
    std::string who = "sim", assignment = s;
    for (const char* prefix : {"sim.", "nmpc.", "indi.", "estimator.", "state_estimator."})
      if (s.rfind(prefix, 0) == 0) who = std::string(prefix, std::strlen(prefix) - 1), assignment = s.substr(std::strlen(prefix));
    options.sets[who].push_back(assignment);
  }
  reject_leftovers(args, "bench control");
  std::filesystem::create_directories(options.out);
  const std::string bin = executable_dir();

  std::map<std::string, std::vector<RunResult>> results;  // condition/controller, by seed
  for (const auto& condition : conditions)
    for (const auto& controller : controllers)
      for (int seed : options.seeds) {
        const auto start = std::chrono::steady_clock::now();
        RunResult r = run_one(condition, controller, seed, options, bin);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (r.ok) {
          const Errors& e = r.errors[kWithRamps];
          std::printf("%-10s %-11s seed %d  quadrotor %5.1f/%5.1f cm  payload %5.1f/%5.1f cm  (%.0f s wall)\n",
                      condition.id.c_str(), controller.id.c_str(), seed, e.quad_rmse, e.quad_max, e.payload_rmse,
                      e.payload_max, wall);
        } else {
          std::printf("%-10s %-11s seed %d  FAILED: %s\n", condition.id.c_str(), controller.id.c_str(), seed,
                      r.failure.c_str());
        }
        std::fflush(stdout);
        results[condition.id + "/" + controller.id].push_back(std::move(r));
      }

  auto runs_of = [&](const std::string& c, const std::string& k) {
    std::vector<const RunResult*> runs;
    if (auto it = results.find(c + "/" + k); it != results.end())
      for (const RunResult& r : it->second) runs.push_back(&r);
    return runs;
  };
  std::ofstream csv(options.out + "/results.csv"), md(options.out + "/results.md");
  csv << "condition,v_max,a_max,controller,seed,window,ok,quad_rmse_cm,quad_max_cm,payload_rmse_cm,payload_max_cm,"
         "failure\n";
  for (const auto& condition : conditions)
    for (const auto& k : controllers) {
      const std::vector<const RunResult*> runs = runs_of(condition.id, k.id);
      for (size_t i = 0; i < runs.size(); ++i)
        for (int w : {kWithRamps, kFullSpeed}) {
          const Errors& e = runs[i]->errors[w];
          csv << condition.id << "," << condition.v_max << "," << condition.a_max << "," << k.id << ","
              << options.seeds[i] << "," << kWindowNames[w] << "," << (runs[i]->ok ? 1 : 0) << "," << e.quad_rmse << ","
              << e.quad_max << "," << e.payload_rmse << "," << e.payload_max << ",\"" << runs[i]->failure << "\"\n";
        }
    }
  char seeds_text[128] = "";
  for (size_t i = 0; i < options.seeds.size(); ++i)
    std::snprintf(seeds_text + std::strlen(seeds_text), sizeof seeds_text - std::strlen(seeds_text), "%s%d",
                  i ? "," : "", options.seeds[i]);
  for (int w : {kWithRamps, kFullSpeed}) {
    md << "\n**Window: " << kWindowNames[w]
       << (w == kWithRamps ? "** (the whole figure-eight, ramps in and out)"
                           : "** (the full-speed laps only, ramps left out)")
       << ". RMSE/MAX in cm, mean over seeds " << seeds_text << ", ± the standard deviation of the RMSE.\n\n";
    md << "| v_max [m/s] | a_max [m/s^2] | condition |";
    std::printf("\nwindow: %s; RMSE/MAX cm, mean over seeds %s, +- sd of RMSE\n%-5s %-5s %-19s |", kWindowNames[w],
                seeds_text, "v_max", "a_max", "condition");
    for (const char* part : {"quadrotor", "payload"})
      for (const auto& k : all_controllers()) {
        md << " " << part << " " << k.label << " |";
        std::printf(" %-17s", (std::string(part).substr(0, 4) + " " + k.id).c_str());
      }
    md << "\n|---|---|---|";
    for (int i = 0; i < 8; ++i) md << "---|";
    md << "\n";
    std::printf("\n");
    for (const auto& condition : conditions) {
      char speeds[64];
      std::snprintf(speeds, sizeof speeds, "| %.1f | %.1f | ", condition.v_max, condition.a_max);
      md << speeds << condition.label << " |";
      std::printf("%-5.1f %-5.1f %-19s |", condition.v_max, condition.a_max, condition.label.c_str());
      for (bool quad : {true, false})
        for (const auto& k : all_controllers()) {
          const std::string text = cell(runs_of(condition.id, k.id), static_cast<Window>(w), quad);
          md << " " << text << " |";
          std::printf(" %-17s", text.c_str());
        }
      md << "\n";
      std::printf("\n");
    }
  }
  // The paper's figures, from the first seed.
  std::vector<std::string> written{"results.csv", "results.md"};
  std::vector<std::pair<std::string, const RunResult*>> weight_runs, hook_runs;
  for (const auto& k : controllers) {
    const auto weight = runs_of("weight200", k.id), hook = runs_of("hook50", k.id);
    if (!weight.empty() && weight.front()->ok && (k.id == "nmpc" || k.id == "force_indi"))
      weight_runs.emplace_back(k.label, weight.front());
    if (!hook.empty() && hook.front()->ok && k.force) hook_runs.emplace_back(k.label, hook.front());
  }
  if (!weight_runs.empty()) {
    plot_tracking(options.out + "/weight200.png", weight_runs);
    written.push_back("weight200.png");
  }
  if (!hook_runs.empty()) {
    const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
    plot_hook(options.out + "/hook50.png", hook_runs, 0.05, vehicle.gravity);
    written.push_back("hook50.png");
  }
  std::printf("\nwrote");
  for (const auto& file : written) std::printf(" %s/%s", options.out.c_str(), file.c_str());
  std::printf("\n");
  bool all_ok = true;
  for (const auto& [key, runs] : results)
    for (const RunResult& r : runs) all_ok = all_ok && r.ok;
  return all_ok ? 0 : 1;
}

}  // namespace autotrans::cli
