#pragma once
// The front end's output: a payload path made of consecutive cubic segments (constant-
// acceleration primitives, c3 = 0, followed by the analytic OBVP shot to the goal), and the
// helpers that turn it into a MINCO seed (intermediate points + piece durations).
// Frame: ENU world; units m, m/s, m/s^2, s. Times are measured from the path start.
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"
#include "autotrans/planner/double_integrator_obvp.hpp"
#include "autotrans/planner/whole_body_bubbles.hpp"

namespace autotrans::planner {

/// A payload waypoint: where the payload is at `time`, and its velocity there.
struct PathWaypoint {
  double time = 0.0;                                  ///< s since path start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s
};

struct KinodynamicPath {
  std::vector<CubicSegment> segments;  ///< contiguous in position and velocity
  /// integral |u|^2 dt + lambda_T * T of the whole path (m^2/s^3).
  double cost = 0.0;

  [[nodiscard]] bool empty() const { return segments.empty(); }
  [[nodiscard]] double duration() const;
  /// State at time t (clamped to [0, duration()]); at a segment boundary the later segment is used.
  [[nodiscard]] Eigen::Vector3d position(double t) const;
  [[nodiscard]] Eigen::Vector3d velocity(double t) const;
  [[nodiscard]] Eigen::Vector3d acceleration(double t) const;
  /// The segment boundaries: start, the end of every segment (size segments + 1).
  [[nodiscard]] std::vector<PathWaypoint> waypoints() const;

 private:
  [[nodiscard]] const CubicSegment& segment_at(double& t) const;  // t -> local time
};

/// Seed for a MINCO trajectory of `durations.size()` pieces (s = 4, minimum snap; N = 7).
struct MincoSeed {
  Eigen::Matrix3d start_state;        ///< columns: position, velocity, acceleration at t = 0
  Eigen::Matrix3d end_state;          ///< same at the end of the path
  Eigen::Matrix3Xd intermediate_points;  ///< 3 x (M - 1), positions at the piece boundaries
  Eigen::VectorXd durations;          ///< M piece durations, s (summing to the path duration unless
                                      ///< PieceAllocation::shortest_duration lengthened some)
};

/// How many MINCO pieces a path gets, and where: pieces at most `near_duration` long
/// where the hanging system passes within `near_clearance` of a solid, at most
/// `free_duration` long elsewhere (free space needs few pieces; every piece costs the
/// optimiser a point, a duration and K quadrature samples).
struct PieceAllocation {
  double near_duration = 1.0;   ///< s, > 0
  double free_duration = 2.0;   ///< s, >= near_duration
  double near_clearance = 1.0;  ///< m, whole-body surface clearance below which a sample is "near"
  int min_pieces = 2;           ///< clamp of the count, >= 1
  int max_pieces = 40;          ///< >= min_pieces
  /// s, in [0, near_duration]: pieces shorter than this are lengthened to it (their points
  /// stay where the path puts them). The front end's shot to a goal a few millimetres away
  /// lasts tens of milliseconds; a MINCO piece that short asks for snap ~ d / T^4 (the
  /// quadrotor's thrust follows the payload's snap through the cable) that L-BFGS cannot
  /// undo, since the cost grows like T^-7 there.
  double shortest_duration = 0.0;
  /// Throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// Cuts the path into M pieces with boundaries at equal steps of the "piece density"
/// n(t) = 1 / near_duration where the whole-body surface clearance (bubbles about the
/// payload with the cable along the path's acceleration, eq. (5)) is below
/// near_clearance, 1 / free_duration elsewhere: N = integral of n over the path (midpoint
/// rule on samples 0.02 s apart), M = clamp(ceil(N), min, max), and piece k ends where the
/// running integral reaches k N / M. Unclamped, no piece is longer than its local target.
/// Finally every duration below shortest_duration is raised to it.
/// Throws std::invalid_argument on an empty path or invalid allocation.
[[nodiscard]] MincoSeed allocate_minco_seed(const KinodynamicPath& path, const PieceAllocation& allocation,
                                            const WholeBodyBubbles& bubbles, double gravity,
                                            const DistanceField& field);

}  // namespace autotrans::planner
