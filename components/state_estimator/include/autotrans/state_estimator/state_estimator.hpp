// State estimator of the quadrotor-cable-payload system: fuses motion capture
// (quadrotor pose, payload position; late and at 200 Hz), the quadrotor IMU (500 Hz)
// and the cable IMU (250 Hz) into the full msg::VehicleState (idl/state.idl) at the
// quadrotor IMU rate. Eigen only, no DDS. Derivation and measured accuracy:
// docs/state_estimator.md.
//
// Frames and units: world ENU (z up), quadrotor body FLU, cable frame of
// cable_frame.hpp; SI units (m, s, rad). Every sample carries the stamp of the time
// it DESCRIBES, on one clock (for motion capture that is its capture time, the
// sample arriving `latency` later).
//
// Two filters (models and Jacobians: error_state.hpp):
//  * quadrotor: error-state EKF, nominal (p, v, q, b_g, b_a), 15 error states,
//    propagated by every quadrotor IMU sample, corrected by the motion capture pose;
//  * payload: EKF on (p_L, v_L, b_c, r), propagated by every cable IMU sample with the
//    specific force rotated to world by the cable frame of the estimated TRUE cable,
//    from the estimated true mount r (body frame; the nominal one plus an unknown
//    offset) to the payload; corrected by the motion capture payload position and,
//    while the cable is taut, by its known length (|d| = l, a pseudo-measurement).
// Latency: each filter keeps a history (ring buffers allocated once, in the
// constructor) of its IMU samples with the state and covariance after each. A motion
// capture sample stamped t_m is applied at the newest history node t_i <= t_m (its
// model extrapolates the node by tau = t_m - t_i, error_state.hpp) and the nodes after
// t_i are propagated again from their stored samples. The result equals that of
// feeding the sample at its stamp, in order (to rounding: the same operations).
// Outliers: a sample whose innovation has a squared Mahalanobis distance
// r^T (H P H^T + R)^-1 r above the gate (chi-square, 6 dof for the quadrotor pose,
// 3 for the payload) is rejected and counted; when no sample has been accepted for
// longer than mocap_timeout, the next one re-initialises that filter's pose instead
// (a motion capture that really moved, e.g. re-origined).
//
// Outputs, at the newest quadrotor IMU sample t (payload extrapolated from its newest
// node to t, at most a cable IMU period):
//   body rates     w = w_m - b_g                        (body)
//   quad accel     a_Q = R (f_m - b_a) - g e_z          (world, gravity removed)
//   payload accel  a_L = C (f_c - b_c) - g e_z          (world, gravity removed; C of the estimated mount)
//   cable          d = p_L - (p_Q + R r_mount), rho = d / |d|,
//                  rho_dot_v = (d_dot - rho (rho . d_dot)) / |d|,
//                  d_dot = v_L - (v_Q + R (w x r_mount));
//                  with cable_rate_blend_time T > 0 the cable gyro w_c supplies the
//                  fast part: rho_dot = rho_dot_g + e, rho_dot_g the nominal cable's rate
//                  from the gyro (nominal_cable_rate_from_gyro, error_state.hpp: the true
//                  cable turns at C w_c, the nominal one also with the body rates through
//                  the mount offset r - r_mount), e the first-order low-pass (time
//                  constant T, at the cable IMU rate) of rho_dot_v - rho_dot_g,
//                  projected orthogonal to rho. Default T = 0: rho_dot_v alone.
// r_mount is the NOMINAL cable mount (config/vehicle.yaml). The true mount differs
// (by 1-3 cm in config/sim.yaml's mismatch); the cable direction and its rate are
// those of the nominal mount, which is the controllers' model. That difference is a
// model error of the controllers, not an estimation error (in the simulator it makes
// the cable direction ~0.94 deg off the true cable while the estimate is 0.03 deg off
// the nominal-mount cable; docs/state_estimator.md). The payload filter, though, needs
// the TRUE cable: the cable IMU reports in its frame, and the frame of a mount 5 cm
// off laterally is 4.3 deg off, which turns ~0.7 m/s^2 of the specific force into a
// horizontal acceleration error. So it estimates the true mount r (reported as
// VehicleStateEstimate::cable_mount) and uses it for that frame and for a_L only.
//
// Cost: ~2.5 us per quadrotor IMU sample, ~2 us per cable IMU sample, ~20 us per motion
// capture sample 4 ms late (docs/state_estimator.md, bench/state_estimator_bench.cpp);
// no allocation after the constructor. Not thread-safe: one thread makes every call.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "autotrans/state_estimator/error_state.hpp"
#include "autotrans/state_estimator/ring_buffer.hpp"

namespace autotrans::state_estimator {

// Defaults: the noise figures of config/sim.yaml (imu, cable_imu, mocap) and the
// nominal vehicle of config/vehicle.yaml.
struct StateEstimatorParams {
  ImuNoiseDensities imu;                  // quadrotor IMU (body frame)
  ImuNoiseDensities cable_imu;            // cable IMU (cable frame)
  double imu_rate_hz = 500;               // Hz, nominal; sizes the history only
  double cable_imu_rate_hz = 250;         // Hz, nominal; sizes the history only
  double mocap_position_sigma = 5e-4;     // m, per axis (quadrotor and payload)
  double mocap_attitude_sigma = 3.4906585039886591e-3;  // rad (0.2 deg), per axis of a small body-frame rotation
  double quad_gate = 27.86;               // squared Mahalanobis distance, chi-square 6 dof at 0.9999
  double payload_gate = 21.11;            // chi-square 3 dof at 0.9999
  double history_length = 0.1;            // s, how late a motion capture sample may be (the buffers hold
                                          // 1.5 times it at the nominal rates: 79 and 42 nodes)
  double mocap_timeout = 0.1;             // s, healthy only while the last accepted sample is younger
  double imu_timeout = 0.02;              // s, the same for the quadrotor IMU; also the largest tau
  double cable_imu_timeout = 0.02;        // s, the same for the cable IMU
  Eigen::Vector3d cable_mount = Eigen::Vector3d::Zero();  // r_mount, nominal, body frame, m
  double cable_length = 0.668;            // l, m; healthy only while |d| > l / 2
  double gravity = 9.81;                  // g, m/s^2
  double cable_rate_blend_time = 0.0;     // T, s, of the cable gyro blend; 0: rate from the relative velocity
                                          // alone (the better since the mount is estimated; tuned on the sim)
  double payload_process_noise = 0.02;    // m/s^2/sqrt(Hz), added (in quadrature) to the cable accelerometer's
                                          // density: what the payload model leaves out (the quadrotor's
                                          // uncertainty, the integration between samples); tuned on the sim
  double mount_sigma = 0.05;              // m, per axis: prior of the true cable mount r around cable_mount,
                                          // estimated for the cable frame; 0: not estimated (the frame of the
                                          // nominal mount)
  double cable_length_sigma = 1e-3;       // m: noise of the pseudo-measurement |d| = cable_length applied with
                                          // each accepted payload sample while the cable is taut; 0: not applied
  double taut_specific_force = 2.0;       // m/s^2: taut (for that pseudo-measurement) while the cable
                                          // accelerometer's specific force up the cable, f_c,z - b_c,z, exceeds it
  double payload_settle_sigma = 0.1;      // m/s^2: healthy only once the payload acceleration's standard
                                          // deviation (payload_acceleration_sigma()) is at most this
  double initial_velocity_sigma = 1.0;    // m/s, both velocities at initialisation (taken as 0)
  double initial_gyro_bias_sigma = 0.02;  // rad/s
  double initial_accel_bias_sigma = 0.3;  // m/s^2, quadrotor accelerometer
  double initial_cable_accel_bias_sigma = 0.3;  // m/s^2, cable accelerometer
  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// One motion capture sample (its velocities are not used).
struct MocapSample {
  double stamp = 0;                                             // s, the time it describes
  Eigen::Vector3d quad_position = Eigen::Vector3d::Zero();        // m, world
  Eigen::Quaterniond quad_attitude = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d payload_position = Eigen::Vector3d::Zero();     // m, world
};

enum class MocapVerdict {
  kAccepted,       // passed the gate, applied
  kRejected,       // failed the gate (counted)
  kInitialised,    // started the filter
  kReinitialised,  // restarted the pose after mocap_timeout without an accepted sample
  kOutOfWindow,    // older than the history, or newer than the IMU by more than imu_timeout
  kOutOfOrder,     // not newer than the previous motion capture sample (counted in out_of_order)
  kWaiting,        // no IMU sample at or before its stamp yet (or the quadrotor not started, for the payload)
};

struct MocapResult {
  MocapVerdict quad = MocapVerdict::kWaiting, payload = MocapVerdict::kWaiting;
  double quad_distance2 = 0, payload_distance2 = 0;  // squared Mahalanobis distances (accepted or rejected)
};

// The fields of msg::VehicleState, plus the estimated biases.
struct VehicleStateEstimate {
  double stamp = 0;                                            // s
  Eigen::Vector3d quad_position, quad_velocity;                // m, m/s, world
  Eigen::Quaterniond quad_attitude;                            // body -> world
  Eigen::Vector3d quad_body_rates;                             // rad/s, body
  Eigen::Vector3d quad_acceleration;                           // m/s^2, world, gravity removed
  Eigen::Vector3d payload_position, payload_velocity;          // m, m/s, world
  Eigen::Vector3d payload_acceleration;                        // m/s^2, world, gravity removed
  Eigen::Vector3d cable_direction;                             // unit, nominal mount -> payload
  Eigen::Vector3d cable_direction_rate;                        // 1/s
  Eigen::Vector3d gyro_bias, accel_bias, cable_accel_bias;     // body, body, cable frame
  Eigen::Vector3d cable_mount;                                 // m, body: the estimated true mount r
};

struct Health {
  bool initialised = false;          // both filters started
  bool imu_fresh = false;            // now - newest IMU stamp <= imu_timeout
  bool cable_imu_fresh = false;      // now - newest cable IMU stamp <= cable_imu_timeout
  bool quad_mocap_fresh = false;     // now - newest accepted quadrotor pose stamp <= mocap_timeout
  bool payload_mocap_fresh = false;  // the same for the payload position
  bool cable_geometry = false;       // |d| > cable_length / 2 (a direction worth publishing)
  bool payload_settled = false;      // payload_acceleration_sigma() has been <= payload_settle_sigma since the
                                     // payload filter's (re)start (it has learnt its cable accelerometer's bias
                                     // and the mount); it then stays settled until the next restart
  bool ok() const {
    return initialised && imu_fresh && cable_imu_fresh && quad_mocap_fresh && payload_mocap_fresh && cable_geometry &&
           payload_settled;
  }
};

struct Counters {
  std::uint64_t imu = 0, cable_imu = 0, mocap = 0;  // samples received
  std::uint64_t out_of_order = 0;        // samples not newer than the previous one of their sensor (dropped)
  std::uint64_t quad_accepted = 0, quad_rejected = 0;
  std::uint64_t payload_accepted = 0, payload_rejected = 0;
  std::uint64_t out_of_window = 0;       // motion capture parts outside the history (dropped)
  std::uint64_t reinitialisations = 0;   // quadrotor or payload restarts after mocap_timeout
  std::uint64_t cable_length_updates = 0;  // taut-cable pseudo-measurements applied
};

class StateEstimator {
 public:
  explicit StateEstimator(const StateEstimatorParams& params);

  // Samples must come in stamp order per sensor; false (and counted) otherwise.
  bool add_imu(const ImuSample& sample);
  bool add_cable_imu(const ImuSample& sample);
  // Any time after the IMU samples up to its stamp (ties: IMU first); rolls back.
  // Motion capture samples must come in stamp order too: applying an older one would
  // re-propagate over (and so drop) the correction of a newer one.
  MocapResult add_mocap(const MocapSample& sample);

  // At the newest quadrotor IMU sample; empty until both filters have started.
  std::optional<VehicleStateEstimate> latest() const;
  Health health(double now) const;
  bool healthy(double now) const { return health(now).ok(); }
  const Counters& counters() const { return counters_; }
  const StateEstimatorParams& params() const { return params_; }
  // Covariances at the newest nodes (15 x 15 error state, 12 x 12 payload), for logs.
  const Matrix15d& quad_covariance() const;
  const Matrix12d& payload_covariance() const;
  // Standard deviation (RMS of the error norm) of the payload acceleration a_L at the
  // newest payload node, from the covariance of p_L, b_c and r; infinite before the start.
  double payload_acceleration_sigma() const;
  // Forgets everything (the history keeps its storage).
  void reset();

 private:
  struct QuadNode {
    ImuSample imu;
    bool valid = false;
    QuadNominal x;
    Matrix15d covariance;
  };
  struct PayloadNode {
    ImuSample imu;
    bool valid = false;
    PayloadNominal x;
    Matrix12d covariance;
    Eigen::Matrix3d frame;         // cable frame of this node's estimated true cable
    Eigen::Vector3d rate_offset;   // e of the cable-rate blend, 1/s, world
  };
  struct Mount {
    Eigen::Vector3d position, velocity;  // nominal mount point, world
    QuadPose quad;                       // the quadrotor (for the estimated mount)
    Eigen::Vector3d rates;               // its body rates w_m - b_g
  };

  // Index of the newest valid node with stamp <= t, or -1.
  template <class Node>
  static long node_at_or_before(const RingBuffer<Node>& nodes, double t);
  Mount mount_at(double t) const;
  void propagate_quad_node(std::size_t k);
  void propagate_payload_node(std::size_t k);
  void initialise_quad(std::size_t i, const MocapSample& sample, bool keep_velocity_and_biases);
  void initialise_payload(std::size_t j, const MocapSample& sample);
  void refresh_payload_frame(std::size_t j);
  void update_cable_length(std::size_t j);
  MocapVerdict update_quad(const MocapSample& sample, double& distance2, long& node);
  MocapVerdict update_payload(const MocapSample& sample, double& distance2, long& node);

  StateEstimatorParams params_;
  double payload_noise_density_;  // quadrature sum of the cable accelerometer's and payload_process_noise
  RingBuffer<QuadNode> quad_;
  RingBuffer<PayloadNode> payload_;
  bool quad_started_ = false, payload_started_ = false;
  bool payload_settled_ = false;  // payload_acceleration_sigma() reached payload_settle_sigma since the payload's start
  double last_quad_mocap_ = 0, last_payload_mocap_ = 0;  // stamps of the newest accepted samples
  std::optional<double> newest_mocap_;                   // stamp of the newest sample received
  Counters counters_;
};

}  // namespace autotrans::state_estimator
