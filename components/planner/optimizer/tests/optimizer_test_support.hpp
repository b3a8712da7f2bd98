#pragma once
// Reproducible problems for the optimiser tests: random MINCO seeds along +x, an exact
// clearance field of spheres placed near the seed's path, and central differences.
#include <Eigen/Core>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "autotrans/planner/trajectory_cost.hpp"
#include "autotrans/planner/trajectory_optimizer.hpp"

namespace autotrans::planner::test {

// Union of balls: clearance = min_k |p - c_k| - r_k (smooth away from bisectors/centres).
class BallField final : public ClearanceField {
 public:
  void add(const Eigen::Vector3d& centre, double radius) { balls_.push_back({centre, radius}); }
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const override {
    double best = std::numeric_limits<double>::infinity();
    gradient = Eigen::Vector3d::UnitZ();
    for (const Ball& ball : balls_) {
      const Eigen::Vector3d offset = p - ball.centre;
      const double value = offset.norm() - ball.radius;
      if (value < best) {
        best = value;
        gradient = offset / offset.norm();
      }
    }
    return best;
  }

 private:
  struct Ball {
    Eigen::Vector3d centre;
    double radius;
  };
  std::vector<Ball> balls_;
};

// M pieces about 1.5 m and 0.6..1.0 s long along +x at z ~ 1.5 m; small random head and
// tail velocity/acceleration/jerk (cable taut).
inline OptimizationSeed random_seed(int pieces, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random3 = [&] { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
  OptimizationSeed s;
  s.head.col(0) = Eigen::Vector3d(0.0, 0.0, 1.5);
  s.tail.col(0) = Eigen::Vector3d(1.5 * pieces, 0.0, 1.5) + 0.2 * random3();
  for (int k = 1; k < 4; ++k) {
    s.head.col(k) = 0.5 * random3();
    s.tail.col(k) = 0.5 * random3();
  }
  s.points.resize(3, pieces - 1);
  for (int i = 0; i + 1 < pieces; ++i) {
    s.points.col(i) = Eigen::Vector3d(1.5 * (i + 1), 0.0, 1.5) + 0.3 * random3();
  }
  s.durations.resize(pieces);
  for (int i = 0; i < pieces; ++i) s.durations(i) = 0.8 + 0.2 * unit(rng);
  return s;
}

// Balls of radius 0.2..0.4 m whose surface passes 0.1..0.35 m from points of the seed's
// path, so that bubbles (payload, cable and quadrotor, up to 0.18 + 0.1 m) overlap them.
inline BallField balls_near_path(const OptimizationSeed& seed, int count, unsigned rng_seed) {
  std::mt19937 rng(rng_seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Minco minco;
  const int pieces = static_cast<int>(seed.durations.size());
  minco.set_conditions(seed.head, seed.tail, pieces);
  minco.set_parameters(seed.points, seed.durations);
  BallField field;
  for (int k = 0; k < count; ++k) {
    const PieceTime at = minco.locate(unit(rng) * minco.total_duration());
    const Eigen::Vector3d on_path = minco.position(at.piece, at.local_time);
    Eigen::Vector3d direction(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    direction.normalize();
    const double radius = 0.2 + 0.2 * unit(rng);
    field.add(on_path + (radius + 0.1 + 0.25 * unit(rng)) * direction, radius);
  }
  return field;
}

// Central differences of cost at x, step h per coordinate.
inline Eigen::VectorXd central_differences(TrajectoryCost& cost, const Eigen::VectorXd& x,
                                           double h) {
  Eigen::VectorXd numeric(x.size()), scratch(x.size()), probe = x;
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    probe(k) = x(k) + h;
    const double up = cost(probe, scratch);
    probe(k) = x(k) - h;
    const double down = cost(probe, scratch);
    probe(k) = x(k);
    numeric(k) = (up - down) / (2.0 * h);
  }
  return numeric;
}

// max_k |a_k - b_k| / max_k |b_k|: the gradient error relative to its largest component.
inline double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}

}  // namespace autotrans::planner::test
