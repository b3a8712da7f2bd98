#pragma once
// Exact distance fields for the front-end tests: unions of axis-aligned boxes and spheres.
// distance() is the Euclidean distance to the nearest solid (negative inside), so it is
// 1-Lipschitz as the whole-body check assumes.
#include <algorithm>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace autotrans::planner::test {

struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

struct Ball {
  Eigen::Vector3d centre;
  double radius;
};

class AnalyticField {
 public:
  AnalyticField& add_box(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
    boxes_.push_back({min, max});
    return *this;
  }
  AnalyticField& add_ball(const Eigen::Vector3d& centre, double radius) {
    balls_.push_back({centre, radius});
    return *this;
  }

  [[nodiscard]] double distance(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Box& box : boxes_) {
      const Eigen::Vector3d outside =
          (box.min - p).cwiseMax(p - box.max).cwiseMax(Eigen::Vector3d::Zero());
      const double inside = std::min(0.0, ((box.min - p).cwiseMax(p - box.max)).maxCoeff());
      best = std::min(best, outside.norm() + inside);
    }
    for (const Ball& ball : balls_) best = std::min(best, (p - ball.centre).norm() - ball.radius);
    return best;
  }

 private:
  std::vector<Box> boxes_;
  std::vector<Ball> balls_;
};

}  // namespace autotrans::planner::test
