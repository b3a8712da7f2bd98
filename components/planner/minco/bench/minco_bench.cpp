// Times one MINCO evaluation as the planner runs it each iteration: set_parameters (assemble,
// banded LU, solve), energy and its partials, adjoint propagation. Prints microseconds per
// evaluation and per piece for M = 5, 20, 100 (linear scaling shows as a flat per-piece time).
#include <chrono>
#include <cstdio>
#include <random>

#include "autotrans/planner/minco.hpp"

int main() {
  using autotrans::planner::BoundaryState;
  using autotrans::planner::Minco;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::printf("%8s %12s %12s %14s\n", "pieces", "repeats", "us/eval", "us/eval/piece");
  for (int pieces : {5, 20, 100}) {
    BoundaryState head = BoundaryState::Zero(), tail = BoundaryState::Zero();
    tail(0, 0) = 2.0 * pieces;
    Eigen::Matrix3Xd points(3, pieces - 1);
    for (int i = 0; i + 1 < pieces; ++i) {
      points.col(i) = Eigen::Vector3d(2.0 * (i + 1) + unit(rng), unit(rng), unit(rng));
    }
    Eigen::VectorXd durations = Eigen::VectorXd::Constant(pieces, 1.0);
    Minco minco;
    minco.set_conditions(head, tail, pieces);
    Eigen::MatrixX3d by_coefficients;
    Eigen::VectorXd by_durations, total_by_durations;
    Eigen::Matrix3Xd by_points;
    const int repeats = 200000 / pieces;
    double checksum = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) {
      durations(r % pieces) = 1.0 + 1e-3 * (r % 7);
      minco.set_parameters(points, durations);
      checksum += minco.energy();
      minco.energy_gradient_coefficients(by_coefficients);
      minco.energy_gradient_durations(by_durations);
      minco.propagate_gradient(by_coefficients, by_durations, by_points, total_by_durations);
      checksum += total_by_durations(0);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double per_eval = 1e6 * seconds / repeats;
    std::printf("%8d %12d %12.2f %14.3f   (checksum %.3e)\n", pieces, repeats, per_eval,
                per_eval / pieces, checksum);
  }
  return 0;
}
