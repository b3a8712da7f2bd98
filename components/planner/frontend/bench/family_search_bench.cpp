// family_search_bench: the kinodynamic A* alone on the planning benchmark's generated
// scenarios (families squares / gap / clutter), on the ESDF the planner uses, with the
// limits the planner gives it (limit_fraction 0.95 of v_max and a_max, taut margin / 0.95).
// Prints per scenario the status, expansions, search time and the path's smallest surface
// clearance and largest cable tilt (dense samples, 1 mm of payload motion), then the success
// rate and median time.
// Usage: family_search_bench [family=gap] [count=20] [seed=1] [samples=N] [tau=T]
//                            [vel_res=V] [pos_res=R] [weight=W] [margin=M] [expansions=E]
//                            [joints=0|1 (check_joint_swing)]
// "joints" in the output: the worst surface clearance of the quadrotor and cable (exact World
// distance) while the cable swings about the payload at each joint, from the incoming to the
// outgoing input's direction.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/planner/scenario_families.hpp"
#include "autotrans/scenario/world.hpp"

namespace {

using namespace autotrans;
using planner::KinodynamicAstar;
using planner::KinodynamicAstarParams;

std::string arg_text(int argc, char** argv, const std::string& key, const std::string& fallback) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(key + "=", 0) == 0) return arg.substr(key.size() + 1);
  }
  return fallback;
}

double arg_value(int argc, char** argv, const std::string& key, double fallback) {
  const std::string text = arg_text(argc, argv, key, "");
  return text.empty() ? fallback : std::atof(text.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const planner::ScenarioFamily family = planner::family_from_name(arg_text(argc, argv, "family", "gap"));
  const int count = static_cast<int>(arg_value(argc, argv, "count", 20));
  const auto seed = static_cast<std::uint64_t>(arg_value(argc, argv, "seed", 1));
  constexpr double kFraction = 0.95;  // config/planner.yaml limit_fraction
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");

  int successes = 0;
  std::vector<double> times;
  std::printf("scenario       status           ms    expansions  min_clear_m  max_tilt_deg\n");
  for (int index = 0; index < count; ++index) {
    const scenario::Scenario problem = planner::generate_scenario(family, seed, index);
    const scenario::World world(problem);
    const planner::Esdf esdf(world, problem.bounds.min, problem.bounds.max, planner::EsdfParams{});

    KinodynamicAstarParams p;  // config/planner.yaml's search section, then the overrides
    p.position_resolution = arg_value(argc, argv, "pos_res", 0.1);
    p.velocity_resolution = arg_value(argc, argv, "vel_res", 0.5);
    p.primitive_duration = arg_value(argc, argv, "tau", 0.25);
    p.input_samples_per_axis = static_cast<int>(arg_value(argc, argv, "samples", 3));
    p.heuristic_weight = arg_value(argc, argv, "weight", 3.0);
    p.max_expansions = static_cast<int>(arg_value(argc, argv, "expansions", 50000));
    p.safety_margin = arg_value(argc, argv, "margin", 0.1);
    p.check_spacing = std::min(0.05, p.safety_margin);
    p.lambda_T = 10.0;
    p.check_joint_swing = arg_value(argc, argv, "joints", 0) != 0;
    p.bounds_min = problem.bounds.min;
    p.bounds_max = problem.bounds.max;
    p.v_max = kFraction * problem.limits.v_max_or(vehicle.v_max);
    p.a_max = kFraction * problem.limits.a_max_or(vehicle.a_max);
    p.tension_epsilon = vehicle.taut_margin / kFraction;
    p.cable_length = vehicle.cable_length;
    p.payload_radius = vehicle.payload_radius;
    p.quadrotor_radius = vehicle.quad_radius;
    KinodynamicAstar search(p);

    const auto t0 = std::chrono::steady_clock::now();
    const auto result = search.search(problem.start.payload, Eigen::Vector3d::Zero(), problem.goal.payload, esdf);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(ms);
    double min_clearance = 1e9, max_tilt = 0.0;
    if (result.ok()) {
      ++successes;
      for (const planner::CubicSegment& s : result.path.segments) {
        const int n = static_cast<int>(std::ceil(s.duration * p.v_max / 1e-3)) + 1;
        for (int k = 0; k <= n; ++k) {
          const double t = s.duration * k / n;
          const Eigen::Vector3d rho = planner::cable_direction(s.acceleration(t), p.gravity);
          max_tilt = std::max(max_tilt, std::acos(std::clamp(-rho.z(), -1.0, 1.0)));
          const Eigen::Vector3d x_l = s.position(t), x_q = x_l - p.cable_length * rho;
          double clearance = std::min(world.signed_distance(x_l) - p.payload_radius,
                                      world.signed_distance(x_q) - p.quadrotor_radius);
          clearance = std::min(clearance, world.segment_clearance(x_l, x_q));
          min_clearance = std::min(min_clearance, clearance);
        }
      }
    }
    // At each joint the cable direction jumps; sweep it between both sides at the joint.
    double joint_clearance = 1e9;
    for (std::size_t i = 1; i < result.path.segments.size(); ++i) {
      const planner::CubicSegment& a = result.path.segments[i - 1];
      const planner::CubicSegment& b = result.path.segments[i];
      const Eigen::Vector3d before = planner::cable_direction(a.acceleration(a.duration), p.gravity);
      const Eigen::Vector3d after = planner::cable_direction(b.acceleration(0.0), p.gravity);
      for (int k = 0; k <= 100; ++k) {
        const Eigen::Vector3d rho = (before + (after - before) * k / 100.0).normalized();
        const Eigen::Vector3d x_l = b.start_position, x_q = x_l - p.cable_length * rho;
        joint_clearance = std::min({joint_clearance, world.signed_distance(x_q) - p.quadrotor_radius,
                                    world.segment_clearance(x_l, x_q)});
      }
    }
    std::printf("%-14s %-14s %8.2f  %10d  %11.4f  %12.1f  joints %.4f\n", problem.name.c_str(),
                to_string(result.status), ms, result.expansions, result.ok() ? min_clearance : 0.0,
                max_tilt * 180.0 / M_PI, result.ok() ? joint_clearance : 0.0);
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    std::printf("success %d/%d  search ms: median %.2f  max %.2f\n", successes, count, times[times.size() / 2],
                times.back());
  }
  return 0;
}
