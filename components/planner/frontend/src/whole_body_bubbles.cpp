#include "autotrans/planner/whole_body_bubbles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autotrans::planner {

Eigen::Vector3d cable_direction(const Eigen::Vector3d& payload_acceleration, double gravity) {
  // eq. (5): rho = -(a + g e_z) / |a + g e_z|
  Eigen::Vector3d thrust_like = payload_acceleration;
  thrust_like.z() += gravity;
  return -thrust_like / thrust_like.norm();
}

WholeBodyBubbles::WholeBodyBubbles(double cable_length, double payload_radius,
                                   double quadrotor_radius, double cable_bubble_radius)
    : cable_length_(cable_length) {
  bubbles_.push_back({0.0, payload_radius});
  bubbles_.push_back({cable_length, quadrotor_radius});
  const int intervals = static_cast<int>(std::ceil(cable_length / (2.0 * cable_bubble_radius)));
  const double spacing = cable_length / intervals;
  const double radius = 0.5 * spacing;
  for (int k = 1; k < intervals; ++k) {
    const double along = k * spacing;
    const bool inside_payload = along + radius <= payload_radius;
    const bool inside_quadrotor = (cable_length - along) + radius <= quadrotor_radius;
    if (!inside_payload && !inside_quadrotor) bubbles_.push_back({along, radius});
  }
}

bool WholeBodyBubbles::clear(const DistanceField& field, const Eigen::Vector3d& payload_position,
                             const Eigen::Vector3d& cable_direction, double margin) const {
  return std::all_of(bubbles_.begin(), bubbles_.end(), [&](const Bubble& bubble) {
    return field.distance(centre(bubble, payload_position, cable_direction)) >=
           bubble.radius + margin;
  });
}

double WholeBodyBubbles::min_surface_clearance(const DistanceField& field,
                                               const Eigen::Vector3d& payload_position,
                                               const Eigen::Vector3d& cable_direction) const {
  double worst = std::numeric_limits<double>::infinity();
  for (const Bubble& bubble : bubbles_) {
    worst = std::min(
        worst, field.distance(centre(bubble, payload_position, cable_direction)) - bubble.radius);
  }
  return worst;
}

}  // namespace autotrans::planner
