// Online estimator of the external forces on the quadrotor (f_Q) and the payload
// (f_L), AutoTrans section V.B, at the sample rate of its inputs (100 Hz).
// World frame ENU, SI units (N, m/s^2, rad/s).
//
// Each update:
//  1. the collective thrust f = k_f sum n_i^2 of the measured rotor speeds (row 0 of
//     G1, indi/propeller_model.hpp) gives the thrust vector t = f R e_z;
//  2. a_Q, a_L, rho and t pass through second-order Butterworth filters of one
//     cut-off (indi/butterworth.hpp), so their phases agree; rho is renormalised;
//  3. the filtered sample enters the sliding window (force_window.hpp: residuals,
//     Huber loss, regulariser towards the window mean);
//  4. L-BFGS (optim/lbfgs.hpp) minimises the window cost, warm-started from the last
//     solution; the new slot starts at the last estimate (the exact per-sample
//     solution for the very first sample).
// The estimate is the window mean of the per-sample forces. The force along the
// cable is unobservable and assigned to the quadrotor (f_L . rho = 0).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "autotrans/estimator/force_window.hpp"
#include "autotrans/indi/butterworth.hpp"
#include "autotrans/indi/propeller_model.hpp"
#include "autotrans/optim/lbfgs.hpp"

namespace autotrans::estimator {

// One measurement, world frame.
struct ForceSample {
  Eigen::Vector3d quad_acceleration = Eigen::Vector3d::Zero();     // a_Q, m/s^2
  Eigen::Vector3d payload_acceleration = Eigen::Vector3d::Zero();  // a_L, m/s^2
  Eigen::Vector3d cable_direction = -Eigen::Vector3d::UnitZ();     // rho, quadrotor -> payload, unit
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();    // R, body to world
  Eigen::Vector4d rotor_speeds = Eigen::Vector4d::Zero();          // measured, rad/s, contract order
};

struct ExternalForces {
  Eigen::Vector3d quad = Eigen::Vector3d::Zero();     // f_Q, N, world
  Eigen::Vector3d payload = Eigen::Vector3d::Zero();  // f_L, N, world (orthogonal to rho)
};

struct ExternalForceEstimatorParams {
  ForceWindowParams window;                         // masses, window size, Huber thresholds, k_r
  indi::PropellerParams propeller;                  // k_f for the collective thrust
  indi::ButterworthParams filter{10.0, 100.0};      // input filters; sample_rate_hz = update rate
  optim::LbfgsParams solver = default_solver();     // per update
  // Throws std::invalid_argument naming the field.
  void validate() const;
  // gradient tolerance 1e-7 N, at most 200 iterations per update.
  static optim::LbfgsParams default_solver();
};

class ExternalForceEstimator {
 public:
  explicit ExternalForceEstimator(const ExternalForceEstimatorParams& params);

  // Filters the sample, solves the window, returns the estimate.
  const ExternalForces& update(const ForceSample& sample);
  // Same without the input filters, for callers that filter themselves.
  const ExternalForces& update_filtered(const WindowSample& sample);
  // Empties the window and the filters.
  void reset();

  const ExternalForces& estimate() const { return estimate_; }
  const optim::LbfgsResult& last_result() const { return last_result_; }
  const ForceWindow& window() const { return window_; }
  // The per-sample forces of the window (6 per slot, see force_window.hpp).
  const Eigen::VectorXd& forces() const { return forces_; }
  const ExternalForceEstimatorParams& params() const { return params_; }

 private:
  ExternalForceEstimatorParams params_;
  indi::PropellerModel propeller_;
  ForceWindow window_;
  optim::Lbfgs solver_;
  indi::ButterworthFilter<3> quad_acceleration_filter_, payload_acceleration_filter_, cable_filter_, thrust_filter_;
  Eigen::VectorXd forces_;
  ExternalForces estimate_;
  optim::LbfgsResult last_result_{optim::LbfgsStatus::kConverged, 0, 0, 0.0};
};

}  // namespace autotrans::estimator
