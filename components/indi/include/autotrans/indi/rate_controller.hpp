// The plain angular-rate controller with the nominal model (no INDI), the
// ablation baseline: body torque by feedback linearisation of the rigid body
// J omega_dot + omega x J omega = tau,
//     tau = J (K (omega_r - omega) + omega_dot_r) + omega x J omega,
// and rotor speeds by the steady allocation n^2 = G1^-1 [f; tau] with the same
// saturation as INDI. An unknown torque d leaves the steady rate error
// J^-1 d / K (per axis for diagonal J and K). Body frame FLU, SI units.
#pragma once

#include "autotrans/indi/rate_loop.hpp"

namespace autotrans::indi {

class RateController {
 public:
  explicit RateController(const RateLoopParams& params);

  // gyro: measured body rates, rad/s.
  RotorCommand update(const RateCommand& command, const Eigen::Vector3d& gyro) const;

  const RateLoopParams& params() const { return params_; }

 private:
  RateLoopParams params_;
  RotorAllocator allocator_;
};

}  // namespace autotrans::indi
