#include "flight_report.hpp"

#include "plot_series.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "autotrans/planner/scene_views.hpp"

namespace autotrans::cli {

using Eigen::Vector3d;

namespace {

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  const double position = fraction * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

void keep_min(std::optional<double>& slot, double value) { slot = slot ? std::min(*slot, value) : value; }

nlohmann::json optional_number(const std::optional<double>& value, double scale = 1.0) {
  return value ? nlohmann::json(*value * scale) : nlohmann::json(nullptr);
}

std::string figure(const std::optional<double>& value, const char* format) {
  if (!value) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), format, *value);
  return text;
}

}  // namespace

FlightReport summarize(const FlightLog& log, const std::vector<sim::TruthRow>& truth, const scenario::World& world,
                       const vehicle::Vehicle& vehicle) {
  FlightReport report;
  report.mission = log.mission;
  report.success = log.success;
  report.failure = log.failure;
  report.goals_total = static_cast<int>(log.goals.size());
  report.goals_reached = static_cast<int>(log.goal_reached_t.size());
  report.sim_time_s = log.sim_time_s;
  report.wall_time_s = log.wall_time_s;
  report.events = log.events;

  // Tracking, from the first step with a trajectory in force.
  double quad_sum = 0, payload_sum = 0, quad_max = 0, payload_max = 0;
  size_t tracked = 0;
  for (const FlightSample& s : log.samples) {
    if (!s.has_reference) continue;
    const double eq = 100 * (s.quad - s.quad_reference).norm(), el = 100 * (s.payload - s.payload_reference).norm();
    quad_sum += eq * eq;
    payload_sum += el * el;
    quad_max = std::max(quad_max, eq);
    payload_max = std::max(payload_max, el);
    ++tracked;
  }
  if (tracked > 0) {
    report.quad_rmse_cm = std::sqrt(quad_sum / static_cast<double>(tracked));
    report.payload_rmse_cm = std::sqrt(payload_sum / static_cast<double>(tracked));
    report.quad_max_cm = quad_max;
    report.payload_max_cm = payload_max;
  }

  // Planning.
  std::vector<double> planning, latencies;
  for (const PlannedPath& plan : log.plans) {
    planning.push_back(plan.planning_ms);
    if (plan.replan) ++report.replans;
    if (plan.replan_latency_ms) latencies.push_back(*plan.replan_latency_ms);
  }
  report.plans = static_cast<int>(log.plans.size());
  if (!planning.empty()) {
    report.planning_median_ms = percentile(planning, 0.5);
    report.planning_max_ms = *std::max_element(planning.begin(), planning.end());
  }
  if (!latencies.empty()) {
    report.replan_latency_median_ms = percentile(latencies, 0.5);
    report.replan_latency_p95_ms = percentile(latencies, 0.95);
  }
  const double first_plan_t = log.plans.empty() ? 0.0 : log.plans.front().received_t;
  const double end_t = log.goal_reached_t.empty() ? log.sim_time_s : log.goal_reached_t.back();
  report.flight_time_s = log.plans.empty() ? 0.0 : std::max(0.0, end_t - first_plan_t);

  // Ground truth: clearances, slack, peaks, path length.
  bool was_taut = true;
  for (size_t k = 0; k < truth.size(); ++k) {
    const sim::PhysicsState& s = truth[k].state;
    keep_min(report.min_clearance_m.quadrotor, world.signed_distance(s.quad_position) - vehicle.quad_radius);
    keep_min(report.min_clearance_m.payload, world.signed_distance(s.payload_position) - vehicle.payload_radius);
    const Eigen::Matrix3d rotation = s.quad_attitude.normalized().toRotationMatrix();
    keep_min(report.min_clearance_m.cable,
             world.segment_clearance(s.payload_position, s.quad_position + rotation * vehicle.cable_mount));
    if (was_taut && !s.cable_taut) ++report.slack_events;
    was_taut = s.cable_taut;
    report.peak_speed = std::max(report.peak_speed, s.payload_velocity.norm());
    report.peak_tilt_deg = std::max(report.peak_tilt_deg, std::acos(std::clamp(rotation(2, 2), -1.0, 1.0)) * 180 / M_PI);
    report.peak_thrust = std::max(report.peak_thrust, vehicle.rotor.thrust_coefficient * s.rotor_speeds.squaredNorm());
    if (k > 0) report.path_length_m += (s.payload_position - truth[k - 1].state.payload_position).norm();
  }
  // Acceleration from velocities 10 ms apart (the log has every physics step).
  for (size_t k = 0, j = 0; k < truth.size(); ++k) {
    while (j < truth.size() && truth[j].t < truth[k].t + 0.01) ++j;
    if (j >= truth.size()) break;
    const double dt = truth[j].t - truth[k].t;
    if (dt > 0)
      report.peak_acceleration = std::max(
          report.peak_acceleration, (truth[j].state.payload_velocity - truth[k].state.payload_velocity).norm() / dt);
  }
  return report;
}

std::string report_json(const FlightReport& report) {
  nlohmann::ordered_json j;
  j["format"] = "autotrans-report/1";
  j["mission"] = report.mission;
  j["success"] = report.success;
  j["failure"] = report.failure;
  j["goals"] = {{"total", report.goals_total}, {"reached", report.goals_reached}};
  j["flight_time_s"] = report.flight_time_s;
  j["sim_time_s"] = report.sim_time_s;
  j["wall_time_s"] = report.wall_time_s;
  j["min_clearance_m"] = {{"quadrotor", optional_number(report.min_clearance_m.quadrotor)},
                          {"cable", optional_number(report.min_clearance_m.cable)},
                          {"payload", optional_number(report.min_clearance_m.payload)}};
  j["tracking_cm"] = {
      {"quadrotor", {{"rmse", optional_number(report.quad_rmse_cm)}, {"max", optional_number(report.quad_max_cm)}}},
      {"payload", {{"rmse", optional_number(report.payload_rmse_cm)}, {"max", optional_number(report.payload_max_cm)}}}};
  j["slack_events"] = report.slack_events;
  j["replans"] = report.replans;
  j["replan_latency_ms"] = {{"median", optional_number(report.replan_latency_median_ms)},
                            {"p95", optional_number(report.replan_latency_p95_ms)}};
  // Beyond the spec (docs/missions.md).
  j["plans"] = report.plans;
  j["planning_ms"] = {{"median", optional_number(report.planning_median_ms)},
                      {"max", optional_number(report.planning_max_ms)}};
  j["path_length_m"] = report.path_length_m;
  j["peak"] = {{"payload_speed", report.peak_speed},
               {"payload_acceleration", report.peak_acceleration},
               {"tilt_deg", report.peak_tilt_deg},
               {"thrust_n", report.peak_thrust}};
  j["events"] = report.events;
  return j.dump(2) + "\n";
}

std::string report_markdown(const FlightReport& report, const std::vector<std::string>& pictures) {
  std::ostringstream out;
  out << "# Mission '" << report.mission << "': " << (report.success ? "success" : "FAILED") << "\n\n";
  if (!report.success) out << "Failure: " << report.failure << "\n\n";
  char line[256];
  out << "| figure | value |\n| --- | --- |\n";
  std::snprintf(line, sizeof(line), "| goals reached | %d of %d |\n", report.goals_reached, report.goals_total);
  out << line;
  std::snprintf(line, sizeof(line), "| flight time | %.2f s (simulated %.2f s, wall %.2f s) |\n", report.flight_time_s,
                report.sim_time_s, report.wall_time_s);
  out << line;
  std::snprintf(line, sizeof(line), "| payload path length | %.2f m |\n", report.path_length_m);
  out << line;
  out << "| tracking, quadrotor RMSE / MAX | " << figure(report.quad_rmse_cm, "%.1f") << " / "
      << figure(report.quad_max_cm, "%.1f") << " cm |\n";
  out << "| tracking, payload RMSE / MAX | " << figure(report.payload_rmse_cm, "%.1f") << " / "
      << figure(report.payload_max_cm, "%.1f") << " cm |\n";
  out << "| min clearance quadrotor / cable / payload | " << figure(report.min_clearance_m.quadrotor, "%.3f") << " / "
      << figure(report.min_clearance_m.cable, "%.3f") << " / " << figure(report.min_clearance_m.payload, "%.3f")
      << " m |\n";
  std::snprintf(line, sizeof(line),
                "| peak payload speed / acceleration | %.2f m/s / %.2f m/s^2 |\n| peak tilt / thrust | %.1f deg / "
                "%.2f N |\n| cable slack events | %d |\n",
                report.peak_speed, report.peak_acceleration, report.peak_tilt_deg, report.peak_thrust,
                report.slack_events);
  out << line;
  out << "| plans / replans | " << report.plans << " / " << report.replans << " |\n";
  out << "| planning time median / max | " << figure(report.planning_median_ms, "%.1f") << " / "
      << figure(report.planning_max_ms, "%.1f") << " ms |\n";
  out << "| replan latency median / p95 | " << figure(report.replan_latency_median_ms, "%.1f") << " / "
      << figure(report.replan_latency_p95_ms, "%.1f") << " ms |\n\n";
  if (!report.events.empty()) {
    out << "## Events\n\n";
    for (const auto& event : report.events) out << "- " << event << "\n";
    out << "\n";
  }
  for (const auto& picture : pictures) out << "![" << picture << "](" << picture << ")\n\n";
  out << "The flight from above and from the side: [flight.mp4](flight.mp4)\n";
  return out.str();
}

namespace {

const cv::Scalar kQuadColour(200, 60, 0), kPayloadColour(0, 120, 255), kPlanColour(0, 170, 0);

}  // namespace

std::vector<std::string> write_flight_plots(const std::string& dir, const FlightLog& log,
                                            const std::vector<sim::TruthRow>& truth, const scenario::World& world) {
  std::vector<std::string> written;
  // Paths: the solids in the band the flight swept, planned payload paths (green, the
  // later ones darker), the flown payload (orange) and quadrotor (blue), goals.
  {
    Vector3d lo = Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& row : truth)
      for (const Vector3d& p : {row.state.quad_position, row.state.payload_position})
        lo = lo.cwiseMin(p - Vector3d::Constant(0.2)), hi = hi.cwiseMax(p + Vector3d::Constant(0.2));
    if (truth.empty()) lo = world.scenario().bounds.min, hi = world.scenario().bounds.max;
    planner::ScenePicture picture = planner::scene_picture(world, lo, hi, 40.0, 2400, 24);
    for (const planner::SceneView* view : {&picture.top, &picture.side}) {
      for (size_t i = 0; i < log.plans.size(); ++i) {
        const double shade = log.plans.size() == 1 ? 1.0 : 0.4 + 0.6 * static_cast<double>(i) / (log.plans.size() - 1);
        const cv::Scalar colour(60 * (1 - shade) + 40, 120 + 80 * (1 - shade), 60 * (1 - shade) + 40);
        const auto& path = log.plans[i].payload;
        for (size_t k = 1; k < path.size(); ++k)
          cv::line(picture.image, view->pixel(path[k - 1]), view->pixel(path[k]), colour, 1, cv::LINE_AA);
      }
      for (size_t k = 10; k < truth.size(); k += 10) {
        cv::line(picture.image, view->pixel(truth[k - 10].state.quad_position), view->pixel(truth[k].state.quad_position),
                 kQuadColour, 1, cv::LINE_AA);
        cv::line(picture.image, view->pixel(truth[k - 10].state.payload_position),
                 view->pixel(truth[k].state.payload_position), kPayloadColour, 2, cv::LINE_AA);
      }
      if (!truth.empty())
        cv::drawMarker(picture.image, view->pixel(truth.front().state.payload_position), cv::Scalar(0, 160, 0),
                       cv::MARKER_CROSS, 14, 2);
      for (size_t g = 0; g < log.goals.size(); ++g) {
        cv::drawMarker(picture.image, view->pixel(log.goals[g]), cv::Scalar(0, 0, 200), cv::MARKER_TILTED_CROSS, 14, 2);
        cv::putText(picture.image, std::to_string(g + 1), view->pixel(log.goals[g]) + cv::Point(6, -6),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
      }
    }
    cv::putText(picture.image,
                log.mission + ": payload flown (orange), quadrotor flown (blue), planned payload paths (green, later "
                              "darker), start (+), goals (x)",
                cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    planner::write_png(picture.image, dir + "/paths.png");
    written.push_back("paths.png");
  }
  const double t0 = log.samples.empty() ? 0.0 : log.samples.front().t;
  const double t1 = log.samples.empty() ? 1.0 : std::max(log.samples.back().t, t0 + 1e-3);
  {
    Curve quad{"quadrotor", kQuadColour, {}}, payload{"payload", kPayloadColour, {}};
    for (const auto& s : log.samples) {
      if (!s.has_reference) continue;
      quad.points.emplace_back(s.t, 100 * (s.quad - s.quad_reference).norm());
      payload.points.emplace_back(s.t, 100 * (s.payload - s.payload_reference).norm());
    }
    cv::Mat image(300, 1000, CV_8UC3, cv::Scalar(255, 255, 255));
    draw_series(image, cv::Rect(0, 0, 1000, 300), "tracking error |x - x_ref| against time [s]", "cm",
                {quad, payload}, t0, t1);
    planner::write_png(image, dir + "/tracking.png");
    written.push_back("tracking.png");
  }
  {
    cv::Mat image(600, 1000, CV_8UC3, cv::Scalar(255, 255, 255));
    const char* axis_names[3] = {"x", "y", "z"};
    const cv::Scalar axis_colours[3] = {cv::Scalar(0, 0, 220), cv::Scalar(0, 160, 0), cv::Scalar(220, 0, 0)};
    for (int body = 0; body < 2; ++body) {
      std::vector<Curve> curves;
      for (int axis = 0; axis < 3; ++axis) {
        Curve curve{axis_names[axis], axis_colours[axis], {}};
        for (const auto& s : log.samples)
          if (s.has_force) curve.points.emplace_back(s.t, (body == 0 ? s.force_quad : s.force_payload)[axis]);
        curves.push_back(curve);
      }
      draw_series(image, cv::Rect(0, 300 * body, 1000, 300),
                  body == 0 ? "estimated external force on the quadrotor against time [s]"
                            : "estimated external force on the payload against time [s]",
                  "N", curves, t0, t1);
    }
    planner::write_png(image, dir + "/forces.png");
    written.push_back("forces.png");
  }
  return written;
}

void write_flight_csv(const std::string& path, const FlightLog& log) {
  std::ofstream out(path);
  out << "t,goal,quad_x,quad_y,quad_z,payload_x,payload_y,payload_z,has_reference,quad_ref_x,quad_ref_y,quad_ref_z,"
         "payload_ref_x,payload_ref_y,payload_ref_z,has_force,force_quad_x,force_quad_y,force_quad_z,force_payload_x,"
         "force_payload_y,force_payload_z\n";
  out.precision(9);
  for (const auto& s : log.samples) {
    out << s.t << "," << s.goal;
    for (const Vector3d* v : {&s.quad, &s.payload}) out << "," << v->x() << "," << v->y() << "," << v->z();
    out << "," << (s.has_reference ? 1 : 0);
    for (const Vector3d* v : {&s.quad_reference, &s.payload_reference})
      out << "," << v->x() << "," << v->y() << "," << v->z();
    out << "," << (s.has_force ? 1 : 0);
    for (const Vector3d* v : {&s.force_quad, &s.force_payload}) out << "," << v->x() << "," << v->y() << "," << v->z();
    out << "\n";
  }
  if (!out) throw std::runtime_error(path + ": cannot write the flight log");
}

void write_plans_csv(const std::string& path, const FlightLog& log) {
  std::ofstream out(path);
  out << "plan,received_t,replan,x,y,z\n";
  out.precision(9);
  for (size_t i = 0; i < log.plans.size(); ++i)
    for (const Vector3d& p : log.plans[i].payload)
      out << i << "," << log.plans[i].received_t << "," << (log.plans[i].replan ? 1 : 0) << "," << p.x() << ","
          << p.y() << "," << p.z() << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write the planned paths");
}

}  // namespace autotrans::cli
