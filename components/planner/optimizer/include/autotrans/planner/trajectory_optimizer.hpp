#pragma once
// The AutoTrans spatio-temporal trajectory optimiser (paper section IV): minimises the
// TrajectoryCost (trajectory_cost.hpp) over the MINCO interior points and virtual times
// with L-BFGS (Lewis-Overton line search) from a seed (e.g. the kinodynamic A* path
// cut by allocate_minco_seed). World frame ENU, SI units.
#include <Eigen/Core>

#include "autotrans/optim/lbfgs.hpp"
#include "autotrans/planner/minco.hpp"
#include "autotrans/planner/trajectory.hpp"
#include "autotrans/planner/trajectory_cost.hpp"

namespace autotrans::planner {

struct TrajectoryOptimizerParams {
  TrajectoryCostParams cost;
  optim::LbfgsParams lbfgs{.memory = 16,
                           .gradient_tolerance = 1e-5,
                           .relative_cost_tolerance = 1e-6,
                           .past = 3,
                           .max_iterations = 300};
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// Where to start: fixed head/tail states and the initial interior points and durations.
struct OptimizationSeed {
  BoundaryState head = BoundaryState::Zero();  // columns: position, velocity, acceleration, jerk
  BoundaryState tail = BoundaryState::Zero();
  Eigen::Matrix3Xd points;     // 3 x (M - 1), m
  Eigen::VectorXd durations;   // M, s, > 0
};

struct OptimizationResult {
  PayloadTrajectory trajectory;  // degree 7, M pieces, the optimum found
  optim::LbfgsStatus status = optim::LbfgsStatus::kNonFinite;
  int iterations = 0;
  int evaluations = 0;
  double cost = 0.0;
  CostBreakdown breakdown;       // at the returned point
  OptimizationSeed solution;     // the returned point as a seed (for warm restarts)
};

// MINCO coefficients as a PayloadTrajectory (pieces' 8 x 3 blocks transposed).
PayloadTrajectory to_payload_trajectory(const Minco& minco);

class TrajectoryOptimizer {
 public:
  // Keeps a reference to `field` (must outlive the optimiser). Validates params.
  TrajectoryOptimizer(const TrajectoryOptimizerParams& params, const ClearanceField& field);

  // Runs L-BFGS from the seed. Throws std::invalid_argument on an inconsistent seed.
  OptimizationResult optimize(const OptimizationSeed& seed);

  const TrajectoryOptimizerParams& params() const { return params_; }

 private:
  TrajectoryOptimizerParams params_;
  TrajectoryCost cost_;
};

}  // namespace autotrans::planner
