// The independent validity check of a payload trajectory against a scenario
// (../shared/specs/scenario-v1.md, "What makes a trajectory valid").
//
// Written apart from the planner on purpose: it shares no code with the flatness
// map or the optimiser's penalties. The quadrotor position comes from the cable
// direction rho = -(a_L + g e_z)/|a_L + g e_z| at each sample, and the quadrotor's
// acceleration (for the thrust) from central finite differences of that sampled
// position, not from analytic derivatives. Collisions are checked against the exact
// geometry of scenario::World, not an ESDF. World frame ENU, SI units.
#pragma once

#include <string>
#include <vector>

#include "autotrans/planner/trajectory.hpp"
#include "autotrans/scenario/scenario.hpp"
#include "autotrans/scenario/world.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::planner {

// What a trajectory is checked against: a vehicle's masses, geometry and limits (zero
// until set from one; validate() refuses zeros), and the check's own tolerances.
struct CheckLimits {
  double quadrotor_mass = 0;    // kg
  double payload_mass = 0;      // kg
  double cable_length = 0;      // m
  double gravity = 0;           // m/s^2
  double quadrotor_radius = 0;  // m
  double payload_radius = 0;    // m
  double thrust_min = 0;        // N
  double thrust_max = 0;        // N
  double tilt_max_deg = 0;      // deg
  double v_max = 0;             // m/s
  double a_max = 0;             // m/s^2
  double taut_margin = 0;       // a_L.z >= -g + margin, m/s^2
  // Each dynamic limit may be exceeded by this fraction (penalty methods approach
  // their bounds from outside): thrust in [0.98 f_min, 1.02 f_max], tilt <= 1.02
  // tilt_max, speed <= 1.02 v_max, acceleration <= 1.02 a_max, a_L.z + g >= 0.98 margin.
  double tolerance = 0.02;
  double sample_step = 0.001;       // s (the spec asks for 2 ms or finer)
  double start_tolerance = 1e-3;    // m and m/s: the start is a boundary condition
  double goal_position_tolerance = 0.05;      // m
  double goal_speed_tolerance = 0.05;         // m/s
  double goal_acceleration_tolerance = 0.1;   // m/s^2
  // Skip clearance queries at samples that provably cannot be below the smallest
  // clearance (see check_trajectory); the result is the same as querying every sample.
  bool skip_far_samples = true;

  CheckLimits() = default;
  // The vehicle's quantities and its own limits.
  explicit CheckLimits(const vehicle::Vehicle& vehicle);
  // The vehicle with the scenario's limit overrides (limits.v_max, limits.a_max).
  static CheckLimits for_vehicle(const vehicle::Vehicle& vehicle, const scenario::Scenario& scenario);
  void validate() const;  // throws std::invalid_argument naming the field
};

struct CheckReport {
  bool valid = false;
  // One line per kind of failure, with the first time it happened and the worst value.
  std::vector<std::string> failures;
  int samples = 0;
  int clearance_queries = 0;  // world distance queries made (3 per sample without skipping)
  // Extremes over all samples (what a benchmark table shows).
  double min_clearance_payload = 0, min_clearance_cable = 0, min_clearance_quadrotor = 0;  // m
  double min_thrust = 0, max_thrust = 0;  // N
  double max_tilt_deg = 0;
  double max_speed = 0, max_acceleration = 0;
  double min_vertical_acceleration = 0;  // min a_L.z, m/s^2
};

CheckReport check_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory,
                             const CheckLimits& limits);

// The same with the start and goal payload positions given instead of the scenario's
// (replanning from a moving vehicle: the world's geometry stays, its endpoints do not).
CheckReport check_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory,
                             const CheckLimits& limits, const Eigen::Vector3d& start_payload,
                             const Eigen::Vector3d& goal_payload);

}  // namespace autotrans::planner
