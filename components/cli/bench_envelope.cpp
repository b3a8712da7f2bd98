// `autotrans bench envelope`: where the stack flies, degrades or crashes when the true
// vehicle and its surroundings differ from the model. Every point is a flight of the
// 4 m/s figure-eight (the speed4.0 row of Table II, control_run.hpp) with one mismatch,
// or with two at once (pairs of each axis's extremes), for the full stack (NMPC with
// force and INDI) and the baseline (plain NMPC on the rate PID).
//
// A point flies when no seed crashed and the quadrotor's RMSE over the full-speed part
// of the figure-eight is at most --limit cm (10 by default) on every seed; it degrades
// when it did not crash but missed that; it crashes when the simulator ended a seed's
// flight on a crash. Writes results.csv (every run), results.md (the tables) and
// envelope.png (the picture: one strip per axis, then the pair matrices).
//
//   autotrans bench envelope [--axes a,b,..] [--controllers a,b] [--seeds 1] [--no-pairs] [--held-out]
//                            [--limit CM] [--out DIR] [--set ...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.hpp"
#include "control_run.hpp"
#include "options.hpp"

namespace autotrans::cli {

namespace {

// One value along an axis: its label and the simulator settings that make it.
struct AxisPoint {
  std::string label;
  std::vector<std::string> sim_sets;
  bool extreme = false;  // flown in the pairs
};

struct Axis {
  std::string id, label;
  std::vector<AxisPoint> points;
};

std::string format(const char* pattern, double value) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

// Wind of `speed` m/s blowing towards azimuth `azimuth_deg` (from +x, counter-clockwise)
// and `elevation_deg` above the horizon; gusty: the fan's turbulence of bench control
// (15 % intensity, 1 m length scale, docs/simulator.md "Fan wind").
AxisPoint wind_point(double speed, double azimuth_deg, double elevation_deg, bool gusty, bool extreme) {
  const double az = azimuth_deg * M_PI / 180, el = elevation_deg * M_PI / 180;
  AxisPoint p;
  char label[96];
  const std::string tilt = elevation_deg > 0   ? format(", %.0f deg up", elevation_deg)
                           : elevation_deg < 0 ? format(", %.0f deg down", -elevation_deg)
                                               : "";
  std::snprintf(label, sizeof label, "%s %.3g m/s to %.0f deg%s", gusty ? "gusty" : "steady", speed, azimuth_deg,
                tilt.c_str());
  p.label = label;
  p.sim_sets = {format("wind.mean_x=%.4f", speed * std::cos(el) * std::cos(az)),
                format("wind.mean_y=%.4f", speed * std::cos(el) * std::sin(az)),
                format("wind.mean_z=%.4f", speed * std::sin(el))};
  if (gusty) p.sim_sets.insert(p.sim_sets.end(), {format("wind.gust_sigma=%.4f", 0.15 * speed), "wind.gust_length=1.0"});
  p.extreme = extreme;
  return p;
}

// The axes and their ranges (the issue's: at least these). The mass is hooked on
// `hook_delay` s after the figure-eight starts, so it arrives in flight.
std::vector<Axis> all_axes(double hook_time) {
  std::vector<Axis> axes;
  Axis motor{"motor_tau", "motor time constant (true / model)", {}};
  for (double s : {0.5, 1.5, 2.0, 2.5})
    motor.points.push_back({format("%.1fx", s), {format("mismatch.time_constant_scale=%.2f", s)}, s == 0.5 || s == 2.5});
  axes.push_back(motor);
  Axis thrust{"thrust_k", "thrust coefficient (true / model)", {}};
  for (double s : {0.85, 0.925, 1.075, 1.15})
    thrust.points.push_back(
        {format("%.3gx", s), {format("mismatch.thrust_coefficient_scale=%.4f", s)}, s == 0.85 || s == 1.15});
  axes.push_back(thrust);
  Axis mass{"hook_mass", "mass hooked on in flight", {}};
  for (double m : {0.1, 0.2, 0.3})
    mass.points.push_back({format("+%.0f g", 1000 * m),
                           {format("added_mass=%.3f", m), format("added_mass_time=%.2f", hook_time)},
                           m == 0.3});
  axes.push_back(mass);
  // The true mount minus the modelled one, body frame (the default is 1 / -0.5 / -3 cm).
  Axis mount{"mount", "cable mount offset (true - model)", {}};
  auto mount_point = [](const char* label, double x, double y, double z, bool extreme) {
    return AxisPoint{label,
                     {format("mismatch.mount_offset_x=%.4f", x), format("mismatch.mount_offset_y=%.4f", y),
                      format("mismatch.mount_offset_z=%.4f", z)},
                     extreme};
  };
  mount.points.push_back(mount_point("0 cm", 0, 0, 0, false));
  mount.points.push_back(mount_point("5 cm forward", 0.05, 0, 0, true));
  mount.points.push_back(mount_point("5 cm down", 0, 0, -0.05, false));
  mount.points.push_back(mount_point("5 cm diagonal", 0.0289, -0.0289, -0.0289, false));
  axes.push_back(mount);
  Axis latency{"mocap_latency", "motion-capture latency", {}};
  for (double l : {0.01, 0.02})
    latency.points.push_back({format("%.0f ms", 1000 * l), {format("mocap.latency_s=%.3f", l)}, l == 0.02});
  axes.push_back(latency);
  Axis wind{"wind", "wind (towards)", {}};
  for (double az : {0.0, 90.0, 180.0, 270.0}) wind.points.push_back(wind_point(9, az, 0, false, false));
  for (double az : {0.0, 90.0, 180.0, 270.0}) wind.points.push_back(wind_point(9, az, 0, true, az == 0 || az == 90));
  wind.points.push_back(wind_point(9, 225, -20, true, false));
  wind.points.push_back(wind_point(4.5, 45, 0, true, false));
  axes.push_back(wind);
  return axes;
}

// The held-out set: other values from the same ranges (and a seed of their own, chosen
// by the caller), never used to tune anything; each axis's one point is its extreme.
std::vector<Axis> held_out_axes(double hook_time) {
  auto one = [](const char* id, const char* label, const std::string& value, std::vector<std::string> sets) {
    return Axis{id, label, {AxisPoint{value, std::move(sets), true}}};
  };
  std::vector<Axis> axes;
  axes.push_back(one("motor_tau", "motor time constant (true / model)", "2.2x", {"mismatch.time_constant_scale=2.2"}));
  axes.push_back(one("thrust_k", "thrust coefficient (true / model)", "0.88x", {"mismatch.thrust_coefficient_scale=0.88"}));
  axes.push_back(one("hook_mass", "mass hooked on in flight", "+250 g",
                     {"added_mass=0.25", format("added_mass_time=%.2f", hook_time + 1.5)}));
  axes.push_back(one("mount", "cable mount offset (true - model)", "4 cm left, 2 cm down",
                     {"mismatch.mount_offset_x=0", "mismatch.mount_offset_y=0.04", "mismatch.mount_offset_z=-0.02"}));
  axes.push_back(one("mocap_latency", "motion-capture latency", "15 ms", {"mocap.latency_s=0.015"}));
  Axis wind{"wind", "wind (towards)", {wind_point(8, 135, 0, true, true)}};
  axes.push_back(wind);
  return axes;
}

enum class Outcome { kFlies, kDegrades, kCrashes, kError };

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kFlies: return "flies";
    case Outcome::kDegrades: return "degrades";
    case Outcome::kCrashes: return "crashes";
    case Outcome::kError: return "error";
  }
  return "";
}

// One point of the envelope: its settings and, per controller, the runs over the seeds.
struct EnvelopePoint {
  std::string axis_a, label_a, axis_b, label_b;  // axis_b empty: a single mismatch ("" "nominal": none)
  std::vector<std::string> sim_sets;
  std::map<std::string, std::vector<RunResult>> runs;  // by controller id

  std::string id() const {
    if (axis_a == "nominal") return "none (the model's vehicle)";
    std::string text = axis_a + "=" + label_a;
    if (!axis_b.empty()) text += " + " + axis_b + "=" + label_b;
    return text;
  }
};

// The worst seed decides: any crash, else any error, else the largest full-speed RMSE.
struct Verdict {
  Outcome outcome = Outcome::kFlies;
  double quad_rmse = 0, quad_max = 0, payload_rmse = 0;  // full speed, worst seed, cm
  std::string failure;
};

Verdict verdict(const std::vector<RunResult>& runs, double limit_cm) {
  Verdict v;
  bool crashed = false, errored = false;
  for (const RunResult& r : runs) {
    if (r.crashed) crashed = true, v.failure = r.failure;
    else if (!r.ok) errored = true, v.failure = v.failure.empty() ? r.failure : v.failure;
    else {
      v.quad_rmse = std::max(v.quad_rmse, r.errors[kFullSpeed].quad_rmse);
      v.quad_max = std::max(v.quad_max, r.errors[kFullSpeed].quad_max);
      v.payload_rmse = std::max(v.payload_rmse, r.errors[kFullSpeed].payload_rmse);
    }
  }
  v.outcome = crashed ? Outcome::kCrashes
              : errored ? Outcome::kError
              : v.quad_rmse <= limit_cm ? Outcome::kFlies
                                        : Outcome::kDegrades;
  return v;
}

std::string verdict_text(const Verdict& v) {
  if (v.outcome == Outcome::kCrashes) return "crash";
  if (v.outcome == Outcome::kError) return "error";
  return format("%.1f", v.quad_rmse);
}

cv::Scalar outcome_colour(Outcome o) {  // BGR
  switch (o) {
    case Outcome::kFlies: return {120, 200, 120};
    case Outcome::kDegrades: return {60, 170, 250};
    case Outcome::kCrashes: return {80, 80, 230};
    case Outcome::kError: return {200, 200, 200};
  }
  return {255, 255, 255};
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.42, int thickness = 1) {
  cv::putText(image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, {0, 0, 0}, thickness, cv::LINE_AA);
}

void draw_cell(cv::Mat& image, const cv::Rect& box, const Verdict* v) {
  cv::rectangle(image, box, v ? outcome_colour(v->outcome) : cv::Scalar(235, 235, 235), cv::FILLED);
  cv::rectangle(image, box, {255, 255, 255}, 1);
  if (!v) return;
  const std::string text = verdict_text(*v);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &baseline);
  put_text(image, text, {box.x + (box.width - size.width) / 2, box.y + (box.height + size.height) / 2});
}

// envelope.png. Top: one strip per axis, a column per value, the full stack's cell above
// the baseline's; the number is the quadrotor's RMSE at full speed (cm, worst seed).
// Below: per controller, the matrix of the pairs of extremes (the diagonal: the
// extreme alone).
void plot_envelope(const std::string& path, const std::vector<Axis>& axes, const std::vector<EnvelopePoint>& points,
                   const std::vector<Controller>& controllers, double limit_cm) {
  auto find = [&](const std::string& a, const std::string& la, const std::string& b,
                  const std::string& lb) -> const EnvelopePoint* {
    for (const EnvelopePoint& p : points)
      if ((p.axis_a == a && p.label_a == la && p.axis_b == b && p.label_b == lb) ||
          (p.axis_a == b && p.label_a == lb && p.axis_b == a && p.label_b == la))
        return &p;
    return nullptr;
  };
  std::map<std::pair<const EnvelopePoint*, std::string>, Verdict> verdicts;
  auto verdict_of = [&](const EnvelopePoint* p, const std::string& controller) -> const Verdict* {
    if (!p || !p->runs.count(controller)) return nullptr;
    auto key = std::make_pair(p, controller);
    if (!verdicts.count(key)) verdicts[key] = verdict(p->runs.at(controller), limit_cm);
    return &verdicts[key];
  };
  const int label_width = 150, cell_w = 112, cell_h = 24, margin = 10;
  size_t max_values = 1;
  for (const Axis& a : axes) max_values = std::max(max_values, a.points.size() + 1);
  std::vector<std::pair<const Axis*, const AxisPoint*>> extremes;
  for (const Axis& a : axes)
    for (const AxisPoint& p : a.points)
      if (p.extreme) extremes.emplace_back(&a, &p);
  const int strip_h = static_cast<int>(controllers.size()) * cell_h + 56;
  const int strips_h = static_cast<int>(axes.size()) * strip_h + 72;
  const int matrix_cell = 62, matrix_label = 150;
  const int matrix_side = matrix_label + static_cast<int>(extremes.size()) * matrix_cell;
  const bool has_pairs = std::any_of(points.begin(), points.end(), [](const EnvelopePoint& p) { return !p.axis_b.empty(); });
  const int width = std::max(std::max(label_width + static_cast<int>(max_values) * cell_w,
                             has_pairs ? static_cast<int>(controllers.size()) * (matrix_side + margin) : 0),
                             760) +
                    2 * margin;
  const int height = strips_h + (has_pairs ? matrix_side + 40 : 0) + margin;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(image, "Robustness envelope, 4 m/s figure-eight: the quadrotor's RMSE at full speed [cm], worst seed",
           {margin, 20}, 0.45, 1);
  put_text(image, format("green: flies (no crash, <= %.0f cm); orange: degrades (no crash); red: crashes", limit_cm),
           {margin, 40}, 0.42);
  int y = 56;
  const EnvelopePoint* nominal = find("nominal", "", "", "");
  for (const Axis& axis : axes) {
    // The axis on its own line; a column's label on two ("gusty 9 m/s" / "to 90 deg").
    put_text(image, axis.label, {margin, y + 14}, 0.45, 1);
    const int cells_y = y + 48;
    for (size_t k = 0; k < controllers.size(); ++k)
      put_text(image, controllers[k].label, {margin + 10, cells_y + static_cast<int>(k + 1) * cell_h - 8}, 0.38);
    int x = margin + label_width;
    auto column = [&](const std::string& label, const EnvelopePoint* p) {
      const size_t split = label.find(" to ");
      put_text(image, label.substr(0, split), {x + 2, y + 30}, 0.36);
      if (split != std::string::npos) put_text(image, label.substr(split + 1), {x + 2, y + 43}, 0.36);
      for (size_t k = 0; k < controllers.size(); ++k)
        draw_cell(image, {x, cells_y + static_cast<int>(k) * cell_h, cell_w, cell_h}, verdict_of(p, controllers[k].id));
      x += cell_w;
    };
    column("model (none)", nominal);
    for (const AxisPoint& p : axis.points) column(p.label, find(axis.id, p.label, "", ""));
    y += strip_h;
  }
  if (has_pairs) {
    y += 20;
    for (size_t k = 0; k < controllers.size(); ++k) {
      const int x0 = margin + static_cast<int>(k) * (matrix_side + margin);
      put_text(image, controllers[k].label + ": pairs of extremes", {x0, y}, 0.45, 1);
      for (size_t i = 0; i < extremes.size(); ++i) {
        // The row's axis, then its value on one or two lines.
        const std::string& value = extremes[i].second->label;
        const size_t split = value.find(" to ");
        const int row_y = y + 20 + static_cast<int>(i) * matrix_cell;
        put_text(image, extremes[i].first->id, {x0, row_y + 18}, 0.34);
        put_text(image, value.substr(0, split), {x0, row_y + 34}, 0.34);
        if (split != std::string::npos) put_text(image, value.substr(split + 1), {x0, row_y + 50}, 0.34);
        put_text(image, std::to_string(i + 1), {x0 + matrix_label + static_cast<int>(i) * matrix_cell + 4, y + 16}, 0.36);
        put_text(image, std::to_string(i + 1),
                 {x0 + matrix_label - 16, y + 20 + static_cast<int>(i) * matrix_cell + matrix_cell / 2}, 0.36);
        for (size_t j = 0; j < extremes.size(); ++j) {
          const cv::Rect box{x0 + matrix_label + static_cast<int>(j) * matrix_cell, y + 20 + static_cast<int>(i) * matrix_cell,
                             matrix_cell, matrix_cell};
          const EnvelopePoint* p =
              i == j ? find(extremes[i].first->id, extremes[i].second->label, "", "")
              : extremes[i].first == extremes[j].first
                  ? nullptr
                  : find(extremes[i].first->id, extremes[i].second->label, extremes[j].first->id, extremes[j].second->label);
          draw_cell(image, box, verdict_of(p, controllers[k].id));
        }
      }
    }
  }
  cv::imwrite(path, image);
}

constexpr const char* kEnvelopeUsage = R"(usage: autotrans bench envelope [options]   (run inside tests/isolated.sh or on a quiet domain)
  Flies the 4 m/s figure-eight with each mismatch alone and with pairs of each axis's extremes:
    motor_tau      motor time constant 0.5x, 1.5x, 2.0x, 2.5x the model's (extremes 0.5x, 2.5x)
    thrust_k       thrust coefficient 0.85x, 0.925x, 1.075x, 1.15x (extremes 0.85x, 1.15x)
    hook_mass      +100, +200, +300 g hooked on the payload 2 s into the figure-eight (extreme +300 g)
    mount          cable mount offset from the model's: 0, 5 cm forward (extreme), 5 cm down, 5 cm diagonal
    mocap_latency  10, 20 ms (extreme 20 ms; the default is 4 ms)
    wind           9 m/s steady and gusty (15 %, 1 m) towards 0, 90, 180, 270 deg, gusty 9 m/s
                   towards 225 deg and 20 deg down, gusty 4.5 m/s towards 45 deg (extremes: gusty to 0, 90 deg)
  --axes LIST          comma-separated axis ids (default all)
  --controllers LIST   default force_indi,nmpc (the full stack and the baseline)
  --seeds LIST         simulator seeds (default 1); the worst seed decides a point
  --no-pairs           single mismatches only
  --held-out           the held-out set instead (never tuned on; seed 2 unless --seeds): motor 2.2x,
                       thrust 0.88x, +250 g hooked 3.5 s in, mount 4 cm left and 2 cm down, latency 15 ms,
                       gusty 8 m/s wind towards 135 deg; alone and in pairs
  --limit CM           the quadrotor's full-speed RMSE that still counts as flying (default 10)
  --out DIR            results.csv, results.md, envelope.png (default bench_envelope)
  --hover S            hover before the figure-eight, s (default 3)
  --set [sim.|nmpc.|indi.|estimator.|state_estimator.]key=value   applied to every run
)";

}  // namespace

int bench_envelope(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::fputs(kEnvelopeUsage, stdout);
    return 0;
  }
  RunOptions options;
  options.out = "bench_envelope";
  options.seeds = {1};
  if (auto out = take_option(args, "--out"); !out.empty()) options.out = out;
  const std::string seeds_list = take_option(args, "--seeds");
  options.hover = take_number(args, "--hover", 3.0);
  const double limit_cm = take_number(args, "--limit", 10.0);
  if (!(limit_cm > 0)) throw runtime::ConfigError("", 0, "--limit", "must be a positive number of cm");
  const bool pairs = !take_flag(args, "--no-pairs");
  const bool held_out = take_flag(args, "--held-out");
  if (held_out) options.seeds = {2};  // the default of the held-out set; --seeds overrides it
  if (!seeds_list.empty()) options.seeds = parse_seeds(seeds_list);
  const std::string axes_list = take_option(args, "--axes");
  std::string controllers_list = take_option(args, "--controllers");
  if (controllers_list.empty()) controllers_list = "force_indi,nmpc";
  const auto controllers = select_by_id(all_controllers(), controllers_list, "--controllers");
  for (const auto& s : take_all(args, "--set")) add_set(options, s);
  reject_leftovers(args, "bench envelope");
  const auto axes =
      select_by_id(held_out ? held_out_axes(options.hover + 2.0) : all_axes(options.hover + 2.0), axes_list, "--axes");
  std::filesystem::create_directories(options.out);
  const std::string bin = executable_dir();

  std::vector<EnvelopePoint> points;
  points.push_back({"nominal", "", "", "", {}, {}});
  for (const Axis& axis : axes)
    for (const AxisPoint& p : axis.points) points.push_back({axis.id, p.label, "", "", p.sim_sets, {}});
  if (pairs)
    for (size_t a = 0; a < axes.size(); ++a)
      for (size_t b = a + 1; b < axes.size(); ++b)
        for (const AxisPoint& pa : axes[a].points)
          for (const AxisPoint& pb : axes[b].points) {
            if (!pa.extreme || !pb.extreme) continue;
            EnvelopePoint point{axes[a].id, pa.label, axes[b].id, pb.label, pa.sim_sets, {}};
            point.sim_sets.insert(point.sim_sets.end(), pb.sim_sets.begin(), pb.sim_sets.end());
            points.push_back(point);
          }
  std::printf("%zu points x %zu controllers x %zu seeds = %zu flights of the 4 m/s figure-eight\n", points.size(),
              controllers.size(), options.seeds.size(), points.size() * controllers.size() * options.seeds.size());
  for (size_t i = 0; i < points.size(); ++i) {
    EnvelopePoint& point = points[i];
    const Condition condition{"p" + std::to_string(i), point.id(), 4.0, 5.7, point.sim_sets};
    for (const Controller& controller : controllers)
      for (int seed : options.seeds) {
        const auto start = std::chrono::steady_clock::now();
        RunResult r = run_one(condition, controller, seed, options, bin);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (r.ok)
          std::printf("%-4s %-50s %-10s seed %d  quadrotor %6.1f/%6.1f cm  payload %6.1f cm  (%.0f s)\n",
                      condition.id.c_str(), point.id().c_str(), controller.id.c_str(), seed,
                      r.errors[kFullSpeed].quad_rmse, r.errors[kFullSpeed].quad_max, r.errors[kFullSpeed].payload_rmse,
                      wall);
        else
          std::printf("%-4s %-50s %-10s seed %d  %s: %s\n", condition.id.c_str(), point.id().c_str(),
                      controller.id.c_str(), seed, r.crashed ? "CRASH" : "ERROR", r.failure.c_str());
        std::fflush(stdout);
        r.samples.clear();  // the envelope keeps only the figures
        point.runs[controller.id].push_back(std::move(r));
      }
  }

  std::ofstream csv(options.out + "/results.csv"), md(options.out + "/results.md");
  csv << "point,axis_a,value_a,axis_b,value_b,controller,seed,window,ok,crashed,quad_rmse_cm,quad_max_cm,"
         "payload_rmse_cm,payload_max_cm,failure\n";
  for (size_t i = 0; i < points.size(); ++i)
    for (const Controller& k : controllers) {
      const auto& runs = points[i].runs[k.id];
      for (size_t s = 0; s < runs.size(); ++s)
        for (int w : {kWithRamps, kFullSpeed}) {
          const Errors& e = runs[s].errors[w];
          csv << "p" << i << "," << points[i].axis_a << ",\"" << points[i].label_a << "\"," << points[i].axis_b << ",\""
              << points[i].label_b << "\"," << k.id << "," << options.seeds[s] << "," << kWindowNames[w] << ","
              << runs[s].ok << "," << runs[s].crashed << "," << e.quad_rmse << "," << e.quad_max << "," << e.payload_rmse
              << "," << e.payload_max << ",\"" << runs[s].failure << "\"\n";
        }
    }
  md << "Quadrotor RMSE/MAX and payload RMSE at full speed, cm, worst of seeds";
  for (int seed : options.seeds) md << " " << seed;
  md << "; flies: no crash and quadrotor RMSE <= " << limit_cm << " cm.\n\n| mismatch |";
  for (const Controller& k : controllers) md << " " << k.label << " |";
  md << "\n|---|";
  for (size_t k = 0; k < controllers.size(); ++k) md << "---|";
  md << "\n";
  std::map<std::string, std::map<Outcome, int>> tally;  // by controller
  bool any_error = false;
  for (const EnvelopePoint& p : points) {
    md << "| " << p.id() << " |";
    for (const Controller& k : controllers) {
      const Verdict v = verdict(p.runs.at(k.id), limit_cm);
      ++tally[k.id][v.outcome];
      any_error = any_error || v.outcome == Outcome::kError;
      if (v.outcome == Outcome::kFlies || v.outcome == Outcome::kDegrades)
        md << " " << format("%.1f", v.quad_rmse) << "/" << format("%.1f", v.quad_max) << ", "
           << format("%.1f", v.payload_rmse) << (v.outcome == Outcome::kDegrades ? " (degrades)" : "") << " |";
      else
        md << " " << outcome_name(v.outcome) << " |";
    }
    md << "\n";
  }
  std::printf("\n");
  for (const Controller& k : controllers) {
    auto& t = tally[k.id];
    std::printf("%-16s flies at %d of %zu points, degrades at %d, crashes at %d%s\n", k.label.c_str(),
                t[Outcome::kFlies], points.size(), t[Outcome::kDegrades], t[Outcome::kCrashes],
                t[Outcome::kError] ? format(", errors at %.0f", t[Outcome::kError]).c_str() : "");
    md << "\n" << k.label << ": flies at " << t[Outcome::kFlies] << " of " << points.size() << " points, degrades at "
       << t[Outcome::kDegrades] << ", crashes at " << t[Outcome::kCrashes] << ".";
  }
  md << "\n";
  plot_envelope(options.out + "/envelope.png", axes, points, controllers, limit_cm);
  std::printf("wrote %s/results.csv %s/results.md %s/envelope.png\n", options.out.c_str(), options.out.c_str(),
              options.out.c_str());
  return any_error ? 1 : 0;
}

}  // namespace autotrans::cli
