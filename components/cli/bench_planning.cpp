// `autotrans bench planning`: the paper's Table I on this machine. Plans every
// scenario of the generated families (or of a folder), checks each trajectory
// with the independent check, and reports success rate and planning times, with
// the Ipopt backend on a subset side by side; optionally the scaling of planning
// time with trajectory length and obstacle density. A benchmark, not a test: the
// targets are reported, never asserted.
//   autotrans bench planning [--families squares,gap,clutter,gap_wide] [--count N] [--seed S]
//                            [--scenarios DIR] [--ipopt N] [--scaling] [--out DIR]
//                            [--set key=value ...] [--planner-config FILE] [--vehicle-config FILE]
// Exit: 0 the benchmark ran, 2 bad input.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/scenario_families.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/params.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "planner_io.hpp"

namespace autotrans::cli {

namespace {

using runtime::ConfigError;

constexpr const char* kUsage = R"(usage: autotrans bench planning [options]
  --families LIST      comma-separated: squares,gap,clutter,floating,gap_wide,gap_heldout
                       (default the paper's three and gap_wide; gap_heldout is the held-out set)
  --count N            scenarios per family (default 30)
  --seed S             seed of the generated families (default 1)
  --scenarios DIR      plan every *.yaml in DIR instead of the families
  --ipopt N            also plan the first N scenarios of each group with Ipopt (default 3; 0: off)
  --scaling            also measure time against trajectory length and obstacle density
  --out DIR            write scenarios, trajectories, results.csv, results.md, scaling.csv/.png
  --set key=value      override a key of config/planner.yaml (vehicle.KEY: of the vehicle file)
  --planner-config F   another planner configuration file
  --vehicle-config F   another vehicle file (default config/vehicle.yaml; a scenario's own
                       `vehicle:` file applies to it when this is not given)
)";

struct Run {
  std::string group, scenario;
  bool ok = false, valid = false, converged = true;
  double time_ms = 0, cost = 0;  // cost: energy + time, what both backends minimise
  std::string reason;
};

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(position);
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

double stat_of(const planner::PlanOutcome& outcome, const char* key) {
  const auto it = outcome.file.stats.find(key);
  return it == outcome.file.stats.end() ? 0.0 : it->second;
}

Run plan_one(const std::string& group, const scenario::Scenario& problem, const vehicle::Vehicle& vehicle,
             const planner::PlannerParams& params, planner::Backend backend, const std::string& out_dir) {
  const scenario::World world(problem);
  planner::Planner planner(world, vehicle, params);
  const planner::PlanOutcome outcome = planner.plan(backend);
  Run run;
  run.group = group;
  run.scenario = problem.name;
  run.ok = outcome.file.status == "ok";
  run.valid = run.ok && outcome.check.valid;
  run.time_ms = stat_of(outcome, "time_ms.total");
  run.cost = stat_of(outcome, "objective");
  const auto converged = outcome.file.stats.find("converged");
  run.converged = converged == outcome.file.stats.end() || converged->second > 0.5;
  run.reason = run.ok ? (outcome.check.valid ? "" : "check: " + outcome.check.failures.front()) : outcome.file.reason;
  if (!out_dir.empty()) {
    const char* suffix = backend == planner::Backend::kIpopt ? ".ipopt.json" : ".json";
    planner::write_trajectory_file(out_dir + "/" + problem.name + suffix, outcome.file);
  }
  return run;
}

struct GroupSummary {
  std::string group;
  int count = 0, valid = 0;
  double median_ms = 0, p95_ms = 0;
  int ipopt_count = 0, ipopt_valid = 0, ipopt_converged = 0;
  double ipopt_median_ms = 0, lbfgs_subset_median_ms = 0, cost_ratio_median = 0;
};

GroupSummary summarise(const std::string& group, const std::vector<Run>& lbfgs, const std::vector<Run>& ipopt) {
  GroupSummary summary;
  summary.group = group;
  std::vector<double> times;
  std::map<std::string, const Run*> by_name;
  for (const Run& run : lbfgs) {
    if (run.group != group) continue;
    ++summary.count;
    summary.valid += run.valid;
    times.push_back(run.time_ms);
    by_name[run.scenario] = &run;
  }
  summary.median_ms = quantile(times, 0.5);
  summary.p95_ms = quantile(times, 0.95);
  std::vector<double> ipopt_times, subset_times, cost_ratios;
  for (const Run& run : ipopt) {
    if (run.group != group) continue;
    ++summary.ipopt_count;
    summary.ipopt_valid += run.valid;
    summary.ipopt_converged += run.valid && run.converged;
    ipopt_times.push_back(run.time_ms);
    const Run* partner = by_name[run.scenario];
    if (partner) subset_times.push_back(partner->time_ms);
    if (partner && partner->valid && run.valid && run.cost > 0) cost_ratios.push_back(partner->cost / run.cost);
  }
  summary.ipopt_median_ms = quantile(ipopt_times, 0.5);
  summary.lbfgs_subset_median_ms = quantile(subset_times, 0.5);
  summary.cost_ratio_median = quantile(cost_ratios, 0.5);
  return summary;
}

std::string table(const std::vector<GroupSummary>& summaries) {
  std::ostringstream out;
  char line[512];
  out << "| scenarios | n | success | median ms | p95 ms | Ipopt n | Ipopt valid (converged) | Ipopt median ms | "
         "Ipopt / L-BFGS time (same scenarios) | L-BFGS / Ipopt energy+time (median) |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const GroupSummary& s : summaries) {
    const double speedup = s.lbfgs_subset_median_ms > 0 ? s.ipopt_median_ms / s.lbfgs_subset_median_ms : 0.0;
    std::snprintf(line, sizeof line, "| %s | %d | %.1f %% | %.2f | %.2f | %d | %d (%d) | %.0f | %.0fx | %.3f |\n",
                  s.group.c_str(), s.count, s.count ? 100.0 * s.valid / s.count : 0.0, s.median_ms, s.p95_ms,
                  s.ipopt_count, s.ipopt_valid, s.ipopt_converged, s.ipopt_median_ms, speedup,
                  s.cost_ratio_median);
    out << line;
  }
  return out.str();
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

// Median time (with the 5..95 % band) against a parameter, one panel per study.
void plot_scaling(const std::string& path, const std::vector<std::pair<std::string, std::vector<std::array<double, 4>>>>& panels) {
  constexpr int kWidth = 420, kHeight = 300, kMargin = 50;
  cv::Mat image(kHeight, kWidth * static_cast<int>(panels.size()), CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const auto& [label, points] = panels[p];
    if (points.empty()) continue;
    const int x0 = static_cast<int>(p) * kWidth;
    double x_max = 0, y_max = 0;
    for (const auto& point : points) {
      x_max = std::max(x_max, point[0]);
      y_max = std::max(y_max, point[3]);
    }
    x_max *= 1.1;
    y_max = std::max(y_max * 1.1, 1e-3);
    const auto pixel = [&](double x, double y) {
      return cv::Point(x0 + kMargin + static_cast<int>((kWidth - 2 * kMargin) * x / x_max),
                       kHeight - kMargin - static_cast<int>((kHeight - 2 * kMargin) * y / y_max));
    };
    cv::line(image, pixel(0, 0), pixel(x_max, 0), cv::Scalar(0, 0, 0));
    cv::line(image, pixel(0, 0), pixel(0, y_max), cv::Scalar(0, 0, 0));
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& [x, median, low, high] = points[k];
      cv::line(image, pixel(x, low), pixel(x, high), cv::Scalar(160, 160, 160), 2);
      cv::circle(image, pixel(x, median), 4, cv::Scalar(200, 60, 0), cv::FILLED);
      if (k > 0) cv::line(image, pixel(points[k - 1][0], points[k - 1][1]), pixel(x, median), cv::Scalar(200, 60, 0), 1);
      char tick[32];
      std::snprintf(tick, sizeof tick, "%g", x);
      cv::putText(image, tick, pixel(x, 0) + cv::Point(-8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    char top[32];
    std::snprintf(top, sizeof top, "%.1f ms", y_max);
    cv::putText(image, top, pixel(0, y_max) + cv::Point(-45, 0), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    cv::putText(image, label, cv::Point(x0 + kMargin, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  }
  cv::imwrite(path, image);
}

}  // namespace

int bench_planning(std::vector<std::string> args) {
  if (take_flag(args, "-h") || take_flag(args, "--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::string families_text = take_option(args, "--families");
  const double count = take_number(args, "--count", 30);
  const double seed = take_number(args, "--seed", 1);
  const std::string scenarios_dir = take_option(args, "--scenarios");
  const double ipopt_count = take_number(args, "--ipopt", 3);
  const bool scaling = take_flag(args, "--scaling");
  const std::string out_dir = take_option(args, "--out");
  std::string config = take_option(args, "--planner-config");
  const std::string vehicle_config = take_option(args, "--vehicle-config");
  std::vector<std::string> sets = take_all(args, "--set");
  const std::vector<std::string> vehicle_sets = take_vehicle_sets(sets);
  reject_leftovers(args, "bench planning");
  if (count < 1 || count != std::floor(count)) throw ConfigError("", 0, "--count", "expected a whole number >= 1");
  if (ipopt_count < 0 || ipopt_count != std::floor(ipopt_count)) {
    throw ConfigError("", 0, "--ipopt", "expected a whole number >= 0");
  }
  if (config.empty()) config = runtime::config_dir() + "/planner.yaml";
  const planner::PlannerParams params = planner::PlannerParams::from_file(config, sets);
  // The families are generated for this vehicle; a scenario from --scenarios flies its own
  // `vehicle:` file unless --vehicle-config says otherwise.
  planner::FamilyOptions family_options;
  family_options.vehicle = load_vehicle_for(scenario::Scenario{}, vehicle_config, vehicle_sets);
  const auto vehicle_of = [&](const scenario::Scenario& problem) {
    return problem.vehicle ? load_vehicle_for(problem, vehicle_config, vehicle_sets) : family_options.vehicle;
  };
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);

  // The problems, by group.
  std::vector<std::pair<std::string, scenario::Scenario>> problems;
  if (!scenarios_dir.empty()) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(scenarios_dir)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw ConfigError(scenarios_dir, 0, "--scenarios", "no *.yaml scenario files there");
    for (const auto& file : files) problems.emplace_back(scenarios_dir, load_world(file.string()).scenario());
  } else {
    const std::vector<std::string> names =
        families_text.empty() ? std::vector<std::string>{"squares", "gap", "clutter", "gap_wide"} : split_list(families_text);
    for (const std::string& name : names) {
      planner::ScenarioFamily family;
      try {
        family = planner::family_from_name(name);
      } catch (const std::invalid_argument& error) {
        throw ConfigError("", 0, "--families", error.what());
      }
      for (int index = 0; index < static_cast<int>(count); ++index) {
        problems.emplace_back(name,
                              planner::generate_scenario(family, static_cast<std::uint64_t>(seed), index, family_options));
      }
    }
  }
  std::vector<std::string> groups;
  for (const auto& [group, problem] : problems) {
    if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    if (!out_dir.empty()) scenario::save_scenario(problem, out_dir + "/" + problem.name + ".yaml");
  }

  std::vector<Run> lbfgs, ipopt;
  std::map<std::string, int> ipopt_done;
  for (const auto& [group, problem] : problems) {
    const vehicle::Vehicle vehicle = vehicle_of(problem);
    lbfgs.push_back(plan_one(group, problem, vehicle, params, planner::Backend::kLbfgs, out_dir));
    const Run& run = lbfgs.back();
    std::printf("%-14s %-8s %8.2f ms  %s\n", problem.name.c_str(), run.valid ? "valid" : "FAILED", run.time_ms,
                run.reason.c_str());
    if (ipopt_done[group] < static_cast<int>(ipopt_count)) {
      ++ipopt_done[group];
      ipopt.push_back(plan_one(group, problem, vehicle, params, planner::Backend::kIpopt, out_dir));
      std::printf("%-14s %-8s %8.0f ms  (ipopt) %s\n", problem.name.c_str(), ipopt.back().valid ? "valid" : "FAILED",
                  ipopt.back().time_ms, ipopt.back().reason.c_str());
    }
    std::fflush(stdout);
  }
  std::vector<GroupSummary> summaries;
  for (const std::string& group : groups) summaries.push_back(summarise(group, lbfgs, ipopt));
  const std::string markdown = table(summaries);
  std::printf("\n%s", markdown.c_str());
  if (!out_dir.empty()) {
    std::ofstream csv(out_dir + "/results.csv");
    csv << "group,scenario,backend,valid,converged,time_ms,objective,reason\n";
    for (const auto* runs : {&lbfgs, &ipopt}) {
      for (const Run& run : *runs) {
        csv << run.group << "," << run.scenario << "," << (runs == &lbfgs ? "lbfgs" : "ipopt") << "," << run.valid
            << "," << run.converged << "," << run.time_ms << "," << run.cost << ",\"" << run.reason << "\"\n";
      }
    }
    std::ofstream(out_dir + "/results.md") << markdown;
  }

  if (scaling) {
    std::vector<std::pair<std::string, std::vector<std::array<double, 4>>>> panels;
    std::ostringstream csv;
    csv << "study,value,median_ms,p5_ms,p95_ms,success\n";
    const auto study = [&](const std::string& label, planner::ScenarioFamily family, const std::vector<double>& values,
                           const auto& options_for) {
      std::vector<std::array<double, 4>> points;
      for (double value : values) {
        std::vector<double> times;
        int valid = 0;
        for (int index = 0; index < static_cast<int>(count); ++index) {
          const scenario::Scenario problem =
              planner::generate_scenario(family, static_cast<std::uint64_t>(seed), index, options_for(value));
          const Run run = plan_one(label, problem, family_options.vehicle, params, planner::Backend::kLbfgs, "");
          times.push_back(run.time_ms);
          valid += run.valid;
          if (!run.valid) {
            std::printf("scaling %-28s %6g: %s not valid: %s\n", label.c_str(), value, problem.name.c_str(),
                        run.reason.c_str());
          }
        }
        points.push_back({value, quantile(times, 0.5), quantile(times, 0.05), quantile(times, 0.95)});
        csv << label << "," << value << "," << points.back()[1] << "," << points.back()[2] << "," << points.back()[3]
            << "," << static_cast<double>(valid) / count << "\n";
        std::printf("scaling %-28s %6g: median %.2f ms (p5 %.2f, p95 %.2f), success %.0f %%\n", label.c_str(), value,
                    points.back()[1], points.back()[2], points.back()[3], 100.0 * valid / count);
      }
      panels.emplace_back(label, points);
    };
    study("squares: time vs length (m)", planner::ScenarioFamily::kSquares, {10, 20, 40}, [&](double length) {
      planner::FamilyOptions options = family_options;
      options.length = length;
      options.square_count = static_cast<int>(std::lround(12 * length / 20));  // same density
      return options;
    });
    study("clutter: time vs trunks per m^2", planner::ScenarioFamily::kClutter, {0.1, 0.2, 0.3, 0.4},
          [&](double density) {
            planner::FamilyOptions options = family_options;
            options.clutter_density = density;
            return options;
          });
    if (!out_dir.empty()) {
      std::ofstream(out_dir + "/scaling.csv") << csv.str();
      plot_scaling(out_dir + "/scaling.png", panels);
    }
  }
  return 0;
}

}  // namespace autotrans::cli
