#pragma once
// Test helpers for the front end on scenario::World problems: the planner's search
// parameters and a dense exact re-check of a returned path.
#include <algorithm>
#include <cmath>

#include "autotrans/planner/kinodynamic_astar.hpp"
#include "autotrans/scenario/world.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::planner::test {

// config/planner.yaml's search section and the limits the planner derives (0.95 of the
// scenario's v_max and a_max, taut margin / 0.95), with `samples` inputs per axis.
inline KinodynamicAstarParams planner_like_params(const scenario::Scenario& problem, int samples) {
  KinodynamicAstarParams p;
  p.position_resolution = 0.1;
  p.velocity_resolution = 0.5;
  p.primitive_duration = 0.25;
  p.input_samples_per_axis = samples;
  p.heuristic_weight = 3.0;
  p.bounds_min = problem.bounds.min;
  p.bounds_max = problem.bounds.max;
  const vehicle::Vehicle v = vehicle::default_vehicle();
  p.v_max = 0.95 * problem.limits.v_max_or(v.v_max);
  p.a_max = 0.95 * problem.limits.a_max_or(v.a_max);
  p.tension_epsilon = v.taut_margin / 0.95;
  p.cable_length = v.cable_length;
  p.payload_radius = v.payload_radius;
  p.quadrotor_radius = v.quad_radius;
  return p;
}

// Smallest exact surface clearance (World distances) of payload sphere, quadrotor sphere and
// cable over the segments, sampled every 1 mm of payload motion, m.
inline double dense_segment_clearance(const KinodynamicPath& path, const scenario::World& world,
                                      const KinodynamicAstarParams& p) {
  double worst = 1e9;
  for (const CubicSegment& s : path.segments) {
    const int n = static_cast<int>(std::ceil(s.duration * p.v_max / 1e-3)) + 1;
    for (int k = 0; k <= n; ++k) {
      const double t = s.duration * k / n;
      const Eigen::Vector3d rho = cable_direction(s.acceleration(t), p.gravity);
      const Eigen::Vector3d x_l = s.position(t), x_q = x_l - p.cable_length * rho;
      worst = std::min({worst, world.signed_distance(x_l) - p.payload_radius,
                        world.signed_distance(x_q) - p.quadrotor_radius, world.segment_clearance(x_l, x_q)});
    }
  }
  return worst;
}

}  // namespace autotrans::planner::test
