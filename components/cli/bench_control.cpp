// `autotrans bench control`: the control ablation of AutoTrans (Table II) through the
// full DDS stack. Every condition x controller x seed is one flight of the figure-eight
// (control_run.hpp: the participants as separate processes, the state estimated from
// motion capture and the IMUs, errors from the logged ground truth over two windows).
// Prints and writes the tables in the paper's layout (mean over seeds, with the
// spread), results.csv (every run), and the paper's two figures: weight200.png (XY and
// Z tracking errors of both bodies with +200 g, NMPC against NMPC w Force & INDI) and
// hook50.png (the estimated external force when 50 g is hooked on in flight).
//
//   autotrans bench control [--conditions a,b,..] [--controllers a,b,..] [--seeds 1,2,3]
//                           [--out DIR] [--hover S] [--laps N]
//                           [--set [sim.|nmpc.|indi.|estimator.|state_estimator.]key=value ...]
// conditions: speed1.5 speed2.5 speed4.0 speed5.9 weight50 weight200 wind4.5 wind9 hook50
// controllers: nmpc indi force force_indi.  --set without a prefix goes to the simulator.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "autotrans/runtime/node.hpp"
#include "autotrans/vehicle/vehicle.hpp"
#include "commands.hpp"
#include "control_run.hpp"
#include "options.hpp"
#include "plot_series.hpp"

namespace autotrans::cli {

namespace {

using runtime::ConfigError;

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
  RunOptions options;
  const auto conditions = select_by_id(all_conditions(), take_option(args, "--conditions"), "--conditions");
  const auto controllers = select_by_id(all_controllers(), take_option(args, "--controllers"), "--controllers");
  if (auto out = take_option(args, "--out"); !out.empty()) options.out = out;
  if (auto list = take_option(args, "--seeds"); !list.empty()) options.seeds = parse_seeds(list);
  options.hover = take_number(args, "--hover", 3.0);
  options.laps = take_number(args, "--laps", 1.0);
  for (const auto& s : take_all(args, "--set")) add_set(options, s);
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
         "offset_floor_cm,failure\n";
  for (const auto& condition : conditions)
    for (const auto& k : controllers) {
      const std::vector<const RunResult*> runs = runs_of(condition.id, k.id);
      for (size_t i = 0; i < runs.size(); ++i)
        for (int w : {kWithRamps, kFullSpeed}) {
          const Errors& e = runs[i]->errors[w];
          csv << condition.id << "," << condition.v_max << "," << condition.a_max << "," << k.id << ","
              << options.seeds[i] << "," << kWindowNames[w] << "," << (runs[i]->ok ? 1 : 0) << "," << e.quad_rmse << ","
              << e.quad_max << "," << e.payload_rmse << "," << e.payload_max << "," << e.offset_floor << ",\"" << runs[i]->failure << "\"\n";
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
  // The floor under both errors (control_run.hpp, Errors::offset_floor), full speed.
  md << "\n**The floor under both errors** (full speed, cm, mean over seeds " << seeds_text
     << "): quadrotor RMSE + payload RMSE against offset_floor, the RMS distance of the true "
        "quadrotor-to-payload vector from the reference's; the sum cannot be below it.\n\n"
        "| v_max [m/s] | a_max [m/s^2] | condition |";
  for (const auto& k : all_controllers()) md << " " << k.label << " sum / floor |";
  md << "\n|---|---|---|";
  for (size_t i = 0; i < all_controllers().size(); ++i) md << "---|";
  md << "\n";
  for (const auto& condition : conditions) {
    char speeds[64];
    std::snprintf(speeds, sizeof speeds, "| %.1f | %.1f | ", condition.v_max, condition.a_max);
    md << speeds << condition.label << " |";
    for (const auto& k : all_controllers()) {
      double sum = 0, floor = 0;
      int n = 0;
      for (const RunResult* r : runs_of(condition.id, k.id))
        if (r->ok) {
          const Errors& e = r->errors[kFullSpeed];
          sum += e.quad_rmse + e.payload_rmse, floor += e.offset_floor, ++n;
        }
      char text[64] = " - |";
      if (n > 0) std::snprintf(text, sizeof text, " %.1f / %.1f |", sum / n, floor / n);
      md << text;
    }
    md << "\n";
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
