// NMPC references from a payload trajectory: node k of the horizon is the state
// the taut-cable flatness map (planner/flatness.hpp) implies at trajectory time
// t + k * step. World frame ENU, body FLU, SI units; the NMPC's state order
// (nmpc/model.hpp): [x_Q, x_L, v_Q, v_L, rho, rho_dot, q], input [thrust, body rates].
//
// The trajectory is clamped to [0, duration] (PayloadTrajectory::derivative), so
// before its start the reference is the first point and after its end the last
// one; a trajectory that starts and ends at rest (zero derivatives) therefore
// turns into a hover reference there. The yaw is constant (trajectory format 1),
// taken as the Z-X-Y Euler yaw of the flatness map.
#pragma once

#include <vector>

#include "autotrans/nmpc/nmpc.hpp"
#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/trajectory.hpp"

namespace autotrans::control_reference {

// The flatness map's parameters from the NMPC's model (same vehicle).
planner::SystemParams system_params_of(const nmpc::ModelParams& model);

// One reference point from the payload's derivatives (position .. crackle).
nmpc::ReferencePoint reference_point(const planner::FlatnessMap& map, const planner::PayloadDerivatives& derivatives);

class ReferenceSampler {
 public:
  explicit ReferenceSampler(const nmpc::ModelParams& model);

  // Fills out[k] for the trajectory times t + k step, k = 0 .. out.size() - 1.
  // Allocation-free (out keeps its size).
  void sample(const planner::PayloadTrajectory& trajectory, double yaw, double t, double step,
              std::vector<nmpc::ReferencePoint>& out) const;
  // The reference of one instant.
  nmpc::ReferencePoint at(const planner::PayloadTrajectory& trajectory, double yaw, double t) const;
  // Every node the system hanging still with the payload at payload_position.
  void hover(const Eigen::Vector3d& payload_position, double yaw, std::vector<nmpc::ReferencePoint>& out) const;

  const planner::FlatnessMap& flatness() const { return map_; }

 private:
  planner::FlatnessMap map_;
};

// The Z-X-Y Euler yaw of an attitude (the flatness map's heading convention):
// atan2 of the world-frame x/y of the body y axis rotated back by 90 degrees,
// psi = atan2(-R(0,1), R(1,1)).
double zxy_yaw(const Eigen::Quaterniond& attitude);

}  // namespace autotrans::control_reference
