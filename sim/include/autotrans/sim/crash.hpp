// Contact of any body with a solid of the scenario ends a run as a crash: the
// quadrotor sphere (r_Q about its centre of mass), the payload sphere (r_L), and the
// cable segment from the mount point to the payload (autotrans-scenario/1).
#pragma once

#include <optional>
#include <string>

#include "autotrans/scenario/world.hpp"
#include "autotrans/sim/physics.hpp"

namespace autotrans::sim {

struct Crash {
  std::string body;      // "quadrotor", "payload" or "cable"
  std::string obstacle;  // as scenario::Contact names it
  Eigen::Vector3d point; // where, world frame, m
};

class CrashDetector {
 public:
  // Throws scenario::ScenarioError when an OctoMap file of the scenario cannot be read.
  CrashDetector(const scenario::Scenario& scenario, const vehicle::Vehicle& vehicle);
  std::optional<Crash> check(const Physics& physics) const;
  const scenario::World& world() const { return world_; }

 private:
  scenario::World world_;
  double quad_radius_, payload_radius_;
};

}  // namespace autotrans::sim
