// One closed-loop flight of the figure-eight through the full DDS stack, shared by
// `autotrans bench control` (Table II) and `autotrans bench envelope` (the robustness
// envelope). A run starts, as separate processes, autotrans-state-estimator,
// autotrans-estimator (controllers with force), autotrans-nmpc, autotrans-indi (mode
// indi, or plain: the baseline rate PID) and autotrans-sim-bridge (lockstep clock
// master, simulator seed = the run's seed, ground truth logged at 100 Hz), publishes the
// figure-eight (control_reference/figure_eight.hpp) to start after the hover, and
// compares the logged ground truth with the reference: quadrotor and payload position
// error |x - x_ref| (reference from the flatness map), RMSE and MAX in cm, over two
// windows: the whole figure-eight with its ramps in and out, and its full-speed part.
#pragma once

#include <Eigen/Core>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "autotrans/runtime/params.hpp"

namespace autotrans::cli {

// What the simulator is told for one row: the figure-eight's limits and the
// simulator's `--set key=value` overrides (mismatches, wind, added mass).
struct Condition {
  std::string id, label;
  double v_max = 0, a_max = 0;
  std::vector<std::string> sim_sets;
};

struct Controller {
  std::string id, label;
  bool force = false, indi = false;
};

// The four columns of Table II: plain NMPC (the baseline, with the rate PID), with
// INDI, with the force estimate, with both (the full stack).
const std::vector<Controller>& all_controllers();

// The entries of `all` whose ids are listed in `list` (comma-separated; all when
// empty); an unknown id is a ConfigError naming `flag`.
template <class T>
std::vector<T> select_by_id(const std::vector<T>& all, const std::string& list, const std::string& flag) {
  if (list.empty()) return all;
  std::vector<T> chosen;
  std::stringstream stream(list);
  for (std::string id; std::getline(stream, id, ',');) {
    bool found = false;
    for (const auto& item : all)
      if (item.id == id) chosen.push_back(item), found = true;
    if (!found) throw runtime::ConfigError("", 0, flag, "unknown entry '" + id + "'");
  }
  return chosen;
}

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

// RMSE and MAX of the position errors over one window, cm. offset_floor is the RMS of
// |(x_Q - x_L) - (x_Q,ref - x_L,ref)|, how far the true quadrotor-to-payload vector is
// from the reference's: since that vector is e_Q - e_L, |e_Q| + |e_L| >= it at every
// instant, and by Minkowski's inequality quad_rmse + payload_rmse >= offset_floor. The
// reference puts the cable at the centre of mass and leaves out the external forces, so
// an unmodelled mount or a wind's lean of the cable shows here: no controller can bring
// both errors below it together.
struct Errors {
  double quad_rmse = 0, quad_max = 0, payload_rmse = 0, payload_max = 0;
  double offset_floor = 0;
};

// The two error windows: the whole figure-eight (ramps in) and its full-speed part.
enum Window { kWithRamps = 0, kFullSpeed = 1 };
constexpr const char* kWindowNames[] = {"with ramps", "full speed"};

struct RunResult {
  bool ok = false;
  bool crashed = false;  // the simulator ended the flight on a crash (exit 3)
  std::string failure;
  Errors errors[2];  // by Window
  std::vector<Sample> samples;
  std::vector<ForceSample> forces;
  double hook_time = -1;  // s of sim time the weight was hooked on, when it was
};

struct RunOptions {
  std::string out = "bench_control";  // each run writes its logs to out/<condition>_<controller>_s<seed>
  double hover = 3.0, laps = 1.0;
  std::vector<int> seeds{1, 2, 3};
  std::map<std::string, std::vector<std::string>> sets;  // by process: sim, nmpc, indi, estimator, state_estimator
};

// Flies one condition x controller x seed; `bin` holds the participants' executables.
RunResult run_one(const Condition& condition, const Controller& controller, int seed, const RunOptions& options,
                  const std::string& bin);

// "--seeds 1,2,3" (every item an integer >= 1).
std::vector<int> parse_seeds(const std::string& list);

// "--set [sim.|nmpc.|indi.|estimator.|state_estimator.]key=value" into options.sets
// (no prefix: the simulator).
void add_set(RunOptions& options, const std::string& assignment);

}  // namespace autotrans::cli
