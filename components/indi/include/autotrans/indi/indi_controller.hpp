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
// Against a true motor slower or faster than tau_m (README, "Motor time constant"),
// by default: tau_m estimated online from the commands sent and the measured speeds
// (tau_hat, motor_time_constant_estimator.hpp); the G2 term evaluated against a
// first-order motor model n_model (time constant tau_hat, driven by the commands sent)
// instead of n_f; and a motor slower than the model driven harder so that it moves as
// the model's would:
//   [f_tc; tau_c] = G1 n_d^2 + G2 (n_d - n_model) / tau_m,   r = max(1, tau_hat / tau_m),
//   n_c = n_model + r (n_d - n_model)                          (a faster motor: r = 1,
//                                                               G2 with tau_hat).
// The README's "Motor time constant" compares this with the other forms tried (a
// separate rate-feedback filter, a scale on G2, the motor model without compensation,
// a rate gain scheduled on tau_hat), which were not taken.
//
// No integrator: the implicit integration acts through the measured rotor speeds,
// which saturate physically, so the loop cannot wind up.
// Body frame FLU, SI units, rotor speeds rad/s.
#pragma once

#include "autotrans/indi/butterworth.hpp"
#include "autotrans/indi/motor_time_constant_estimator.hpp"
#include "autotrans/indi/rate_loop.hpp"

namespace autotrans::indi {

struct IndiParams {
  RateLoopParams loop;        // J, K_omega, propeller model
  ButterworthParams filter;   // shared by gyro and rotor speeds; sample_rate_hz = update rate
  // Robustness to the true motor time constant (README, "Motor time constant").
  // Estimate tau_m online (motor_time_constant_estimator.hpp) and use the estimate
  // tau_hat in the allocation's G2 term and the motor model (otherwise tau_hat is the
  // model's tau_m). Its nominal_time_constant and filter are taken from loop.propeller
  // and `filter` above.
  bool estimate_time_constant = true;
  MotorTimeConstantEstimatorParams time_constant_estimator;
  // Motor lag compensation, for a motor slower than the model (tau_hat > tau_m): the
  // allocation solves for the speeds n_d a motor of the model's tau_m should be given
  // (G2 against the motor model, with tau_m), and the command sent is
  //     n_c = n_model + r (n_d - n_model),   r = max(1, tau_hat / tau_m),
  // clamped to the speed limits, so the slow motor starts towards n_d at the rate
  // (n_d - n) / tau_m, the one the gains were tuned for. A faster motor is not slowed
  // (r = 1, G2 with tau_hat). Off: the paper's form, G2 (n - n_f) / tau_hat.
  bool compensate_motor_lag = true;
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
  // latest measured rotor speeds (rad/s). allocation.rotor_speeds are the commands to
  // send (n_c); with compensation, allocation.wrench and the saturation flags are
  // those of n_d, what n_c produces on a motor of time constant tau_hat.
  RotorCommand update(const RateCommand& command, const Eigen::Vector3d& gyro, const Eigen::Vector4d& rotor_speeds);

  const Eigen::Vector3d& filtered_rates() const { return gyro_filter_.value(); }
  const Eigen::Vector3d& filtered_angular_acceleration() const { return gyro_filter_.derivative(); }
  const Eigen::Vector4d& filtered_rotor_speeds() const { return rotor_filter_.value(); }
  // tau_f of the last update, N m.
  const Eigen::Vector3d& rotor_torque() const { return rotor_torque_; }
  // tau_hat: the estimate, or the model's tau_m when not estimating, s.
  double time_constant() const { return time_constant_; }
  // The motor model's speeds after the last command (compensate_motor_lag), rad/s.
  const Eigen::Vector4d& modelled_rotor_speeds() const { return modelled_speeds_; }
  const IndiParams& params() const { return params_; }

 private:
  IndiParams params_;
  RotorAllocator allocator_;
  ButterworthFilter<3> gyro_filter_;
  ButterworthFilter<4> rotor_filter_;
  MotorTimeConstantEstimator time_constant_estimator_;
  Eigen::Vector3d rotor_torque_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d modelled_speeds_ = Eigen::Vector4d::Zero();
  double time_constant_ = 0;
  double model_time_constant_ = 0, model_gain_ = 0;  // 1 - e^{-T / tau} cached for this tau
};

}  // namespace autotrans::indi
