// The baseline angular-rate loop, what the AutoTrans vehicle flies without INDI: a
// rate PID in the form of ArduPilot's multicopter rate controller (AC_PID as run by
// AC_AttitudeControl_Multi::rate_controller_run), in physical units: the PID outputs
// an angular acceleration (rad/s^2) that the nominal inertia turns into a torque,
// where ArduPilot outputs a torque normalised by the vehicle's maximum. Per body axis,
// at the sample period T, each update:
//   omega_m       = LPF2(gyro)            2nd-order Butterworth at gyro_cutoff_hz
//                                         (ArduPilot's INS_GYRO_FILTER)
//   e             = omega_r - omega_m
//   P             = K_p e
//   I            <- clamp(I + K_i e T, -I_max, I_max), frozen against the direction of
//                  a saturation of the previous allocation (ArduPilot's limit flags:
//                  while an axis is limited, I may only move towards zero); it never
//                  leaks, so a steady torque (the offset cable mount) stays cancelled
//   D             = -K_d LPF1(d omega_m / dt)   on the measurement (no kick when
//                  omega_r steps); d/dt is the Butterworth's own derivative, then a
//                  first-order low-pass at derivative_cutoff_hz (ArduPilot's FLTD)
//   alpha_c       = P + I + D + K_ff omega_r + omega_dot_r   (omega_dot_r: the NMPC's
//                  feed-forward, as the INDI loop gets it)
//   tau_c         = J alpha_c + omega_m x J omega_m
//   n_c           = steady allocation of [f; tau_c] (rotor_allocation.hpp), the same
//                  saturation as INDI.
// Units: K_p 1/s, K_i 1/s^2, I_max rad/s^2, K_d dimensionless, K_ff 1/s. Body frame
// FLU, SI units. Gains and the procedure that chose them: config/indi.yaml, docs/control.md.
#pragma once

#include <Eigen/Geometry>

#include "autotrans/indi/butterworth.hpp"
#include "autotrans/indi/rate_loop.hpp"

namespace autotrans::indi {

struct RatePidGains {
  Eigen::Vector3d p = Eigen::Vector3d(20, 20, 20);               // K_p, 1/s, positive
  Eigen::Vector3d i = Eigen::Vector3d::Zero();                   // K_i, 1/s^2, >= 0
  Eigen::Vector3d integral_limit = Eigen::Vector3d(20, 20, 10);  // I_max, rad/s^2, >= 0
  Eigen::Vector3d d = Eigen::Vector3d::Zero();                   // K_d, >= 0
  Eigen::Vector3d feedforward = Eigen::Vector3d::Zero();         // K_ff, 1/s, >= 0
};

struct RatePidParams {
  RateLoopParams loop;                 // J and the propeller model (loop.rate_gain is not used)
  RatePidGains gains;
  double gyro_cutoff_hz = 40.0;        // LPF2 on the gyro, Hz
  double derivative_cutoff_hz = 20.0;  // LPF1 on the measured angular acceleration, Hz
  double sample_rate_hz = 500.0;       // update rate, Hz
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class RatePid {
 public:
  explicit RatePid(const RatePidParams& params);

  // Filters at steady state on this gyro reading, integrator and limits cleared.
  // The first update() does it when reset() was never called.
  void reset(const Eigen::Vector3d& gyro);
  // One step at sample_rate_hz; gyro: measured body rates, rad/s.
  RotorCommand update(const RateCommand& command, const Eigen::Vector3d& gyro);

  const Eigen::Vector3d& integrator() const { return integrator_; }
  const Eigen::Vector3d& filtered_rates() const { return gyro_filter_.value(); }
  const RatePidParams& params() const { return params_; }

 private:
  RatePidParams params_;
  RotorAllocator allocator_;
  ButterworthFilter<3> gyro_filter_;
  double derivative_smoothing_ = 0;  // first-order low-pass coefficient of D, in (0, 1]
  Eigen::Vector3d filtered_acceleration_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d integrator_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<bool, 3, 1> limited_ = Eigen::Matrix<bool, 3, 1>::Constant(false);
};

}  // namespace autotrans::indi
