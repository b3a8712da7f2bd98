// The control libraries' model parameters from the vehicle description (DDS-free): what
// the NMPC, the INDI rate loops and the external-force estimator know of the vehicle,
// taken from one vehicle::Vehicle (config/vehicle.yaml), never from the simulator. SI
// units, body frame FLU.
#pragma once

#include "autotrans/estimator/external_force_estimator.hpp"
#include "autotrans/indi/propeller_model.hpp"
#include "autotrans/indi/rate_loop.hpp"
#include "autotrans/nmpc/model.hpp"
#include "autotrans/vehicle/vehicle.hpp"

namespace autotrans::control_config {

// Rotor geometry and motor model (eq. "propeller_model": k_f, k_m, a, beta, J_p, tau_m, speed limits).
indi::PropellerParams propeller_of(const vehicle::Vehicle& vehicle);
// The NMPC's point-mass model: m_Q, m_L, l, g.
nmpc::ModelParams model_of(const vehicle::Vehicle& vehicle);
// The rate loops' inertia and propeller model; rate_gain stays the library default
// (the participant's config sets it).
indi::RateLoopParams rate_loop_of(const vehicle::Vehicle& vehicle);
// The estimator's masses, g and propeller model; window, filter and solver stay the
// library defaults (the participant's config sets them).
estimator::ExternalForceEstimatorParams estimator_of(const vehicle::Vehicle& vehicle);

}  // namespace autotrans::control_config
