// Incremental nonlinear dynamic inversion (INDI) of the angular rates, AutoTrans
// section V.C. Each update, at the IMU rate:
//   omega_f, omega_dot_f   gyro through the second-order Butterworth filter and its
//                          derivative (butterworth.hpp),
//   n_f, n_dot_f           measured rotor speeds through an identical filter,
//   tau_f = [G1 n_f^2 + G2 n_dot_f]_tau         torque the rotors produce now,
//   omega_dot_c = K (omega_r - omega_f) + omega_dot_r,
//   tau_c = tau_f + J (omega_dot_c - omega_dot_f)                     (eq. "indi"),
//   [f_tc; tau_c] = G1 n_c^2 + G2 (n_c - n_f) / tau_m  solved for n_c
// (rotor_allocation.hpp: exact, saturated with thrust > roll/pitch > yaw).
// tau_f - J omega_dot_f is the torque the model does not explain (cable mount
// offset, inertia error, aerodynamics); the increment cancels it without knowing
// it. Both filters share one cut-off, so tau_f and omega_dot_f carry the same
// delay (about 22.5 ms at 10 Hz, 500 Hz).
//
// No integrator: the implicit integration acts through the measured rotor speeds,
// which saturate physically, so the loop cannot wind up.
// Body frame FLU, SI units, rotor speeds rad/s.
#pragma once

#include "autotrans/indi/butterworth.hpp"
#include "autotrans/indi/rate_loop.hpp"

namespace autotrans::indi {

struct IndiParams {
  RateLoopParams loop;        // J, K_omega, propeller model
  ButterworthParams filter;   // shared by gyro and rotor speeds; sample_rate_hz = update rate
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

class IndiController {
 public:
  explicit IndiController(const IndiParams& params);

  // Filters at steady state on these measurements. The first update() does it
  // with its own measurements when reset() was never called.
  void reset(const Eigen::Vector3d& gyro, const Eigen::Vector4d& rotor_speeds);
  // One step, called at filter.sample_rate_hz: gyro (body rates, rad/s) and the
  // latest measured rotor speeds (rad/s).
  RotorCommand update(const RateCommand& command, const Eigen::Vector3d& gyro, const Eigen::Vector4d& rotor_speeds);

  const Eigen::Vector3d& filtered_rates() const { return gyro_filter_.value(); }
  const Eigen::Vector3d& filtered_angular_acceleration() const { return gyro_filter_.derivative(); }
  const Eigen::Vector4d& filtered_rotor_speeds() const { return rotor_filter_.value(); }
  // tau_f of the last update, N m.
  const Eigen::Vector3d& rotor_torque() const { return rotor_torque_; }
  const IndiParams& params() const { return params_; }

 private:
  IndiParams params_;
  RotorAllocator allocator_;
  ButterworthFilter<3> gyro_filter_;
  ButterworthFilter<4> rotor_filter_;
  Eigen::Vector3d rotor_torque_ = Eigen::Vector3d::Zero();
};

}  // namespace autotrans::indi
