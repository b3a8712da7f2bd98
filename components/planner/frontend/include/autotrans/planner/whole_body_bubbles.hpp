#pragma once
// Whole-body geometry of the quadrotor-cable-payload system as a set of spheres
// ("bubbles", AutoTrans section IV-B) for collision checks against a DistanceField.
//
// With a taut cable the cable direction (unit vector from quadrotor to payload) follows from
// the payload acceleration a (paper eq. (5), with the plain norm):
//     rho = -(a + g e_z) / |a + g e_z|,      quadrotor x_Q = x_L - l rho.
// Bubbles: the payload sphere (radius r_L at x_L), the quadrotor sphere (r_Q at x_Q) and
// cable spheres centred at x_L - (k/n) l rho, k = 1..n-1, with n = ceil(l / (2 r_c)) and
// radius l / (2n) <= r_c: every point of the segment x_L..x_Q lies within l/(2n) of a centre,
// so with a 1-Lipschitz field, "clearance(centre) >= radius + margin" for every bubble keeps
// the whole segment at least `margin` from solids. Cable spheres lying entirely inside the
// payload or quadrotor sphere are dropped (the larger sphere's check implies theirs).
// Frame: ENU world, z up, metres.
#include <vector>

#include <Eigen/Core>

#include "autotrans/planner/distance_field.hpp"

namespace autotrans::planner {

/// rho = -(a + g e_z)/|a + g e_z| (eq. (5)); requires a.z > -g (taut cable).
[[nodiscard]] Eigen::Vector3d cable_direction(const Eigen::Vector3d& payload_acceleration,
                                              double gravity);

class WholeBodyBubbles {
 public:
  struct Bubble {
    double distance_from_payload;  ///< m along the cable, from x_L toward x_Q
    double radius;                 ///< m
  };

  /// cable_bubble_radius: the largest radius allowed for a cable sphere (m).
  WholeBodyBubbles(double cable_length, double payload_radius, double quadrotor_radius,
                   double cable_bubble_radius);

  [[nodiscard]] const std::vector<Bubble>& bubbles() const { return bubbles_; }
  [[nodiscard]] double cable_length() const { return cable_length_; }

  /// Centre of a bubble for payload position x_L and cable direction rho.
  [[nodiscard]] static Eigen::Vector3d centre(const Bubble& bubble,
                                              const Eigen::Vector3d& payload_position,
                                              const Eigen::Vector3d& cable_direction) {
    return payload_position - bubble.distance_from_payload * cable_direction;
  }

  /// True when every bubble has clearance >= its radius + margin.
  [[nodiscard]] bool clear(const DistanceField& field, const Eigen::Vector3d& payload_position,
                           const Eigen::Vector3d& cable_direction, double margin) const;

  /// min over bubbles of (clearance - radius), m: the worst surface clearance.
  [[nodiscard]] double min_surface_clearance(const DistanceField& field,
                                             const Eigen::Vector3d& payload_position,
                                             const Eigen::Vector3d& cable_direction) const;

 private:
  double cable_length_;
  std::vector<Bubble> bubbles_;  // payload first, quadrotor second, then cable spheres
};

}  // namespace autotrans::planner
