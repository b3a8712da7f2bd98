#pragma once
// Diffeomorphism between an unconstrained "virtual time" tau in R and a piece duration
// T > 0 [s], so that an unconstrained optimiser can move durations without a bound:
//
//   T(tau) = tau^2 / 2 + tau + 1          for tau > 0   (grows like tau^2: long pieces)
//   T(tau) = 2 / (tau^2 - 2 tau + 2)      for tau <= 0  (tends to 0 as tau -> -inf)
//
// Both branches give T(0) = 1, T'(0) = 1, T''(0) = 1 and T'''(0) = 0, so T is C3 at the
// seam (C2 is what a quasi-Newton method needs), smooth on each side and strictly
// increasing (T' > 0 everywhere). Inverse: tau = sqrt(2T - 1) - 1 for T > 1,
// tau = 1 - sqrt(2/T - 1) for T <= 1.
namespace autotrans::planner {

double duration_from_virtual(double tau);
double virtual_from_duration(double duration);  // duration > 0, else std::invalid_argument
// dT/dtau = tau + 1 (tau > 0), = 4 (1 - tau) / (tau^2 - 2 tau + 2)^2 (tau <= 0).
double duration_derivative(double tau);

}  // namespace autotrans::planner
