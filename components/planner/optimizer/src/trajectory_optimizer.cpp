#include "autotrans/planner/trajectory_optimizer.hpp"

#include <stdexcept>
#include <vector>

namespace autotrans::planner {

void TrajectoryOptimizerParams::validate() const {
  cost.validate();
  lbfgs.validate();
}

PayloadTrajectory to_payload_trajectory(const Minco& minco) {
  constexpr int kN = Minco::kCoefficientsPerPiece;
  std::vector<PolynomialPiece> pieces(static_cast<std::size_t>(minco.pieces()));
  for (int i = 0; i < minco.pieces(); ++i) {
    pieces[static_cast<std::size_t>(i)].duration = minco.durations()(i);
    pieces[static_cast<std::size_t>(i)].coefficients =
        minco.coefficients().middleRows<kN>(kN * i).transpose();
  }
  return PayloadTrajectory(std::move(pieces));
}

TrajectoryOptimizer::TrajectoryOptimizer(const TrajectoryOptimizerParams& params,
                                         const ClearanceField& field)
    : params_((params.validate(), params)), cost_(params.cost, field) {}

OptimizationResult TrajectoryOptimizer::optimize(const OptimizationSeed& seed) {
  const int pieces = static_cast<int>(seed.durations.size());
  if (pieces < 1 || seed.points.cols() != pieces - 1) {
    throw std::invalid_argument("TrajectoryOptimizer: seed needs M >= 1 durations and M - 1 points");
  }
  cost_.set_boundary(seed.head, seed.tail, pieces);
  Eigen::VectorXd x;
  cost_.pack(seed.points, seed.durations, x);
  optim::Lbfgs solver(cost_.dimension(), params_.lbfgs);
  const optim::LbfgsResult run = solver.minimize(cost_, x);

  // Re-evaluate at the returned point: the last evaluation may have been a rejected trial.
  Eigen::VectorXd gradient(x.size());
  OptimizationResult result;
  result.cost = cost_(x, gradient);
  result.status = run.status;
  result.iterations = run.iterations;
  result.evaluations = run.evaluations + 1;
  result.breakdown = cost_.breakdown();
  result.trajectory = to_payload_trajectory(cost_.minco());
  result.solution = {seed.head, seed.tail, cost_.points(), cost_.durations()};
  return result;
}

}  // namespace autotrans::planner
