#include "autotrans/sim/crash.hpp"

namespace autotrans::sim {

CrashDetector::CrashDetector(const scenario::Scenario& scenario, const vehicle::Vehicle& vehicle)
    : world_(scenario), quad_radius_(vehicle.quad_radius), payload_radius_(vehicle.payload_radius) {}

std::optional<Crash> CrashDetector::check(const Physics& physics) const {
  const PhysicsState& s = physics.state();
  if (auto contact = world_.sphere_contact(s.quad_position, quad_radius_))
    return Crash{"quadrotor", contact->obstacle, contact->point};
  if (auto contact = world_.sphere_contact(s.payload_position, payload_radius_))
    return Crash{"payload", contact->obstacle, contact->point};
  if (auto contact = world_.segment_contact(physics.mount_position(), s.payload_position))
    return Crash{"cable", contact->obstacle, contact->point};
  return std::nullopt;
}

}  // namespace autotrans::sim
