#pragma once
// Planning from a moving start, for replanning while a trajectory is being flown: the
// same pipeline as the Planner facade (kinodynamic A* seed, MINCO L-BFGS optimiser,
// retries at higher penalty weights), but the MINCO head is a given state (payload
// position, velocity, acceleration and jerk at the switch time), so the new trajectory
// continues the old one in x_L and its first three derivatives; the tail is the goal at
// rest. The distance field is any ESDF (scenario or mapper map). World frame ENU, SI.
//
// Validity of a result: (1) every whole-body bubble (payload, cable, quadrotor) keeps a
// surface clearance >= request.min_field_clearance in the ESDF at samples every
// `clearance_step`, and (2) the
// independent check (check_trajectory) against `world` passes, except for its "does not
// start at rest" line when the head is moving (the check knows only starts at rest;
// `world`'s scenario start is set to the head position, so the position part of that
// line is 0). `world` holds the exact solids in scenario mode, only the bounds in map
// mode (collisions then come from (1) alone).
#include <optional>
#include <string>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/planner.hpp"
#include "autotrans/planner/trajectory.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner {

struct ReplanRequest {
  BoundaryState head = BoundaryState::Zero();  // columns x_L, v_L, a_L, j_L at t = 0 (m, m/s, ...)
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // payload at rest, m
  double yaw = 0.0;                                // rad, constant yaw of the result
  // The trajectory being flown and the time on it where the head is (nullptr: none). When
  // it ends at the goal it is the first seed: its remainder cut into pieces, the head in
  // place of its state there; only if that result fails the checks does the search run.
  // A swing already under way (mid-slot) then continues instead of being planned anew.
  const PayloadTrajectory* continuation = nullptr;
  double continuation_time = 0.0;  // s on *continuation
  // m, >= 0: the whole-body surface clearance a result must keep in the ESDF. 0 where
  // `world` holds the exact solids (its check decides); in map mode the field is all the
  // planner knows of the solids, and it reads more than the distance to the occupied
  // voxels' faces by up to (sqrt(3) - 1) h / 2 (ParticipantParams::map_clearance).
  double min_field_clearance = 0.0;
};

struct ReplanResult {
  TrajectoryFile file;         // status "ok"/"failed", reason, trajectory, stats as the facade's
  double min_clearance = 0.0;  // m, worst whole-body surface clearance in the ESDF (ok results)
  bool ok() const { return file.status == "ok"; }
};

// world: its scenario gives bounds, limit overrides and name; its obstacles the exact
// check. vehicle: masses, cable, radii and limits planned for (recorded in the result).
// Stats add "seed": 1 when the continuation's seed gave the result, 0 when the search's did.
ReplanResult plan_from_state(const ReplanRequest& request, const scenario::World& world, const Esdf& esdf,
                             const vehicle::Vehicle& vehicle, const PlannerParams& params);

// Worst whole-body surface clearance (m; min over bubbles of ESDF distance - radius) of
// the vehicle's body along the payload trajectory over [from_time, duration] sampled
// every step seconds (and at the end). The bubbles are the vehicle's radii and cable with
// the optimiser's default cable sphere radius. The cable direction follows from a_L
// (eq. (5)); a slack sample (a_L.z <= -g) takes the hanging direction. +infinity when
// from_time is past the end.
double min_surface_clearance(const PayloadTrajectory& trajectory, const Esdf& esdf, const vehicle::Vehicle& vehicle,
                             double from_time, double step = 0.01);

// The vehicle hanging (cable straight down) at `payload` in the ESDF: worst surface
// clearance of its bubbles, m.
double hanging_clearance(const Esdf& esdf, const vehicle::Vehicle& vehicle, const Eigen::Vector3d& payload);

// x_L and its first three derivatives at time t of the trajectory (clamped): a head.
BoundaryState state_at(const PayloadTrajectory& trajectory, double t);

// The stop a planner falls back to when the trajectory being flown runs into a solid and
// no new one is found: one minimum-snap piece (degree 7) from `head` to rest at
// x_L + v_L T / 2 (straight on, where a constant deceleration would stop), lasting
// T = max(|v_L| / deceleration, min_duration). deceleration in m/s^2 (> 0), min_duration
// in s (> 0). Its peak deceleration exceeds |v_L| / T by the polynomial's shape (about
// 1.9x for a start at constant speed).
PayloadTrajectory braking_trajectory(const BoundaryState& head, double deceleration, double min_duration);

}  // namespace autotrans::planner

namespace autotrans::planner {

// Why a goal (payload at rest) cannot be planned to, in words a user can act on, or
// nullopt: a coordinate not finite, the payload sphere not inside the bounds, or the
// hanging system's surface clearance in the ESDF below min_clearance (m).
std::optional<std::string> goal_rejection(const Eigen::Vector3d& goal, const scenario::Bounds& bounds,
                                          const Esdf& esdf, const vehicle::Vehicle& vehicle, double min_clearance);

}  // namespace autotrans::planner
