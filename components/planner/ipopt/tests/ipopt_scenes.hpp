// Problems shared by the Ipopt backend's tests and benchmark: a 6 x 5 x 3 m room, a
// rest-to-rest flight along x at y = 2.5, z = 1.2, optionally with a full-height box
// whose face is 0.1 m beside the straight line.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "autotrans/planner/esdf.hpp"
#include "autotrans/planner/ipopt_backend.hpp"
#include "autotrans/scenario/world.hpp"

namespace autotrans::planner::testing {

inline const Eigen::Vector3d kStart(1.0, 2.5, 1.2);
inline const Eigen::Vector3d kGoal(5.0, 2.5, 1.2);
// Box face at y = 2.6, 0.1 m from the line, x in [2.7, 3.3], floor to ceiling.
inline const scenario::AxisAlignedBox kBesideLine{Eigen::Vector3d(2.7, 2.6, 0.0),
                                                  Eigen::Vector3d(3.3, 3.4, 3.0)};

inline scenario::World room_world(std::vector<scenario::Obstacle> obstacles) {
  scenario::Scenario s;
  s.name = "ipopt-test";
  s.bounds = {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(6.0, 5.0, 3.0)};
  s.start.payload = kStart;
  s.goal.payload = kGoal;
  s.obstacles = std::move(obstacles);
  return scenario::World(std::move(s));
}

inline std::unique_ptr<Esdf> room_esdf(std::vector<scenario::Obstacle> obstacles) {
  const scenario::World world = room_world(std::move(obstacles));
  EsdfParams params;
  params.resolution = 0.1;
  params.max_distance = 2.0;
  return std::make_unique<Esdf>(world, Eigen::Vector3d(0.0, 0.0, 0.0),
                                Eigen::Vector3d(6.0, 5.0, 3.0), params);
}

// Rest to rest from kStart to kGoal; M pieces of equal duration on the straight line.
inline IpoptProblem straight_problem(int pieces, double piece_duration, int samples,
                                     const Esdf& esdf) {
  IpoptProblem problem;
  problem.head = BoundaryState::Zero();
  problem.tail = BoundaryState::Zero();
  problem.head.col(0) = kStart;
  problem.tail.col(0) = kGoal;
  problem.initial_points.resize(3, pieces - 1);
  for (int i = 1; i < pieces; ++i) {
    problem.initial_points.col(i - 1) = kStart + (kGoal - kStart) * (double(i) / pieces);
  }
  problem.initial_durations = Eigen::VectorXd::Constant(pieces, piece_duration);
  problem.bubbles = {{0.0, 0.15}, {1.0, 0.25}};  // payload and quadrotor
  problem.safety_margin = 0.05;
  problem.time_weight = 20.0;
  problem.samples_per_piece = samples;
  problem.esdf = &esdf;
  return problem;
}

}  // namespace autotrans::planner::testing
