#include "autotrans/state_estimator/state_estimator.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "autotrans/state_estimator/cable_frame.hpp"

namespace autotrans::state_estimator {

namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

void require(bool condition, const char* field, const char* what) {
  if (!condition) throw std::invalid_argument(std::string("StateEstimatorParams.") + field + ": " + what);
}

void require_noise(const ImuNoiseDensities& n, const std::string& prefix) {
  auto ok = [](double v) { return std::isfinite(v) && v >= 0; };
  const char* what = "must be finite and >= 0";
  require(ok(n.gyro_noise_density), (prefix + ".gyro_noise_density").c_str(), what);
  require(ok(n.gyro_bias_walk), (prefix + ".gyro_bias_walk").c_str(), what);
  require(ok(n.accel_noise_density), (prefix + ".accel_noise_density").c_str(), what);
  require(ok(n.accel_bias_walk), (prefix + ".accel_bias_walk").c_str(), what);
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

std::size_t history_capacity(double length, double rate_hz) {
  // 1.5 times the nominal count, for rate jitter, plus a few nodes.
  return static_cast<std::size_t>(std::ceil(1.5 * length * rate_hz)) + 4;
}

// Symmetric part, against the drift of rounding.
template <class Matrix>
void symmetrise(Matrix& p) {
  p = 0.5 * (p + p.transpose()).eval();
}

// The Kalman correction of the payload filter with measurement noise `noise` I (Joseph
// form, P = (I - K H) P (I - K H)^T + noise K K^T, kept symmetric) and the state
// moved by dx = K r.
template <int Rows>
void correct_payload(PayloadNominal& x, Matrix12d& covariance, const Eigen::Matrix<double, 12, Rows>& gain,
                     const Eigen::Matrix<double, Rows, 12>& h, double noise,
                     const Eigen::Matrix<double, Rows, 1>& residual) {
  Matrix12d a = Matrix12d::Identity();
  a.noalias() -= gain * h;
  Matrix12d p = a * covariance * a.transpose();
  p.noalias() += noise * gain * gain.transpose();
  covariance = p;
  symmetrise(covariance);
  const Vector12d dx = gain * residual;
  x.position += dx.segment<3>(kPayloadPos);
  x.velocity += dx.segment<3>(kPayloadVel);
  x.accel_bias += dx.segment<3>(kCableBias);
  x.mount += dx.segment<3>(kCableMount);
}

}  // namespace

void StateEstimatorParams::validate() const {
  require_noise(imu, "imu");
  require_noise(cable_imu, "cable_imu");
  const char* pos = "must be finite and > 0";
  require(positive(imu_rate_hz), "imu_rate_hz", pos);
  require(positive(cable_imu_rate_hz), "cable_imu_rate_hz", pos);
  require(positive(mocap_position_sigma), "mocap_position_sigma", pos);
  require(positive(mocap_attitude_sigma), "mocap_attitude_sigma", pos);
  require(positive(quad_gate), "quad_gate", pos);
  require(positive(payload_gate), "payload_gate", pos);
  require(positive(history_length), "history_length", pos);
  require(history_length * imu_rate_hz <= 1e5 && history_length * cable_imu_rate_hz <= 1e5, "history_length",
          "must hold at most 1e5 samples");
  require(positive(mocap_timeout), "mocap_timeout", pos);
  require(positive(imu_timeout), "imu_timeout", pos);
  require(positive(cable_imu_timeout), "cable_imu_timeout", pos);
  require(cable_mount.allFinite(), "cable_mount", "must be finite");
  require(positive(cable_length), "cable_length", pos);
  require(positive(gravity), "gravity", pos);
  require(std::isfinite(cable_rate_blend_time) && cable_rate_blend_time >= 0, "cable_rate_blend_time",
          "must be finite and >= 0");
  require(std::isfinite(payload_process_noise) && payload_process_noise >= 0, "payload_process_noise",
          "must be finite and >= 0");
  require(std::isfinite(mount_sigma) && mount_sigma >= 0 && mount_sigma < 0.5 * cable_length, "mount_sigma",
          "must be finite, >= 0 and below half the cable length");
  require(std::isfinite(cable_length_sigma) && cable_length_sigma >= 0, "cable_length_sigma",
          "must be finite and >= 0");
  require(std::isfinite(taut_specific_force) && taut_specific_force >= 0, "taut_specific_force",
          "must be finite and >= 0");
  require(positive(payload_settle_sigma), "payload_settle_sigma", pos);
  require(positive(initial_velocity_sigma), "initial_velocity_sigma", pos);
  require(positive(initial_gyro_bias_sigma), "initial_gyro_bias_sigma", pos);
  require(positive(initial_accel_bias_sigma), "initial_accel_bias_sigma", pos);
  require(positive(initial_cable_accel_bias_sigma), "initial_cable_accel_bias_sigma", pos);
}

StateEstimator::StateEstimator(const StateEstimatorParams& params)
    : params_((params.validate(), params)),
      payload_noise_density_(std::hypot(params.cable_imu.accel_noise_density, params.payload_process_noise)),
      quad_(history_capacity(params.history_length, params.imu_rate_hz)),
      payload_(history_capacity(params.history_length, params.cable_imu_rate_hz)) {}

void StateEstimator::reset() {
  quad_.clear();
  payload_.clear();
  quad_started_ = payload_started_ = payload_settled_ = false;
  last_quad_mocap_ = last_payload_mocap_ = 0;
  newest_mocap_.reset();
  counters_ = Counters{};
}

template <class Node>
long StateEstimator::node_at_or_before(const RingBuffer<Node>& nodes, double t) {
  // Valid nodes are a suffix of the buffer; the wanted one is near its end.
  for (long i = static_cast<long>(nodes.size()) - 1; i >= 0; --i) {
    const Node& node = nodes[static_cast<std::size_t>(i)];
    if (!node.valid) return -1;
    if (node.imu.stamp <= t) return i;
  }
  return -1;
}

namespace {

// Newest sample (valid or not) with stamp <= t, or -1.
template <class Node>
long sample_at_or_before(const RingBuffer<Node>& nodes, double t) {
  for (long i = static_cast<long>(nodes.size()) - 1; i >= 0; --i)
    if (nodes[static_cast<std::size_t>(i)].imu.stamp <= t) return i;
  return -1;
}

}  // namespace

StateEstimator::Mount StateEstimator::mount_at(double t) const {
  long i = node_at_or_before(quad_, t);
  if (i < 0) {
    // t before the oldest valid node: extrapolate that one back.
    i = static_cast<long>(quad_.size()) - 1;
    while (i > 0 && quad_[static_cast<std::size_t>(i - 1)].valid) --i;
  }
  const QuadNode& node = quad_[static_cast<std::size_t>(i)];
  const double tau = t - node.imu.stamp;
  const Eigen::Matrix3d r = node.x.attitude.toRotationMatrix();
  const Eigen::Vector3d acceleration = r * (node.imu.linear_acceleration - node.x.accel_bias) - params_.gravity * kUp;
  const Eigen::Vector3d rate = node.imu.angular_velocity - node.x.gyro_bias;
  Mount m;
  m.quad.position = node.x.position + node.x.velocity * tau + 0.5 * tau * tau * acceleration;
  m.quad.rotation = tau == 0 ? r : (node.x.attitude * so3_exp(rate * tau)).toRotationMatrix();
  m.position = m.quad.position + r * params_.cable_mount;
  m.rates = rate;
  m.velocity = node.x.velocity + acceleration * tau + r * rate.cross(params_.cable_mount);
  return m;
}

void StateEstimator::propagate_quad_node(std::size_t k) {
  const QuadNode& previous = quad_[k - 1];
  QuadNode& node = quad_[k];
  Matrix15d f;
  node.x = propagate_quad(previous.x, previous.imu, node.imu, params_.gravity, &f);
  node.covariance.noalias() = f * previous.covariance * f.transpose();
  add_quad_process_noise(node.covariance, node.imu.stamp - previous.imu.stamp, params_.imu);
  symmetrise(node.covariance);
  node.valid = true;
}

void StateEstimator::propagate_payload_node(std::size_t k) {
  const PayloadNode& previous = payload_[k - 1];
  PayloadNode& node = payload_[k];
  const double dt = node.imu.stamp - previous.imu.stamp;
  const Mount mount0 = mount_at(previous.imu.stamp), mount = mount_at(node.imu.stamp);
  Matrix12d f;
  node.x = propagate_payload(previous.x, mount0.quad, previous.imu.linear_acceleration, mount.quad,
                             node.imu.linear_acceleration, dt, params_.gravity, &f);
  node.covariance.noalias() = f * previous.covariance * f.transpose();
  add_payload_process_noise(node.covariance, dt, payload_noise_density_, params_.cable_imu.accel_bias_walk);
  symmetrise(node.covariance);
  const Eigen::Matrix3d frame = payload_cable_frame(node.x, mount.quad);
  node.frame = frame;
  node.rate_offset.setZero();
  const Eigen::Vector3d d = node.x.position - mount.position;
  const double length = d.norm();
  if (params_.cable_rate_blend_time > 0 && length > 1e-6) {
    const Eigen::Vector3d rho = d / length, d_dot = node.x.velocity - mount.velocity;
    const Eigen::Vector3d from_velocity = (d_dot - rho * rho.dot(d_dot)) / length;
    const Eigen::Vector3d from_gyro = nominal_cable_rate_from_gyro(
        frame * node.imu.angular_velocity, cable_vector(node.x.position, mount.quad, node.x.mount), d,
        mount.quad.rotation, mount.rates, node.x.mount - params_.cable_mount);
    const double alpha = dt / (params_.cable_rate_blend_time + dt);
    node.rate_offset = previous.rate_offset + alpha * (from_velocity - from_gyro - previous.rate_offset);
  }
  node.valid = true;
}

bool StateEstimator::add_imu(const ImuSample& sample) {
  ++counters_.imu;
  if (!quad_.empty() && !(sample.stamp > quad_.back().imu.stamp)) {
    ++counters_.out_of_order;
    return false;
  }
  const bool continue_filter = !quad_.empty() && quad_.back().valid;
  QuadNode& node = quad_.push();
  node.imu = sample;
  node.valid = false;
  if (continue_filter) propagate_quad_node(quad_.size() - 1);
  return true;
}

bool StateEstimator::add_cable_imu(const ImuSample& sample) {
  ++counters_.cable_imu;
  if (!payload_.empty() && !(sample.stamp > payload_.back().imu.stamp)) {
    ++counters_.out_of_order;
    return false;
  }
  const bool continue_filter = !payload_.empty() && payload_.back().valid;
  PayloadNode& node = payload_.push();
  node.imu = sample;
  node.valid = false;
  if (continue_filter) propagate_payload_node(payload_.size() - 1);
  return true;
}

namespace {

// Position and velocity block of a (re)start from a position measured tau after the
// node: p = p_m - v tau, so dp = n - tau dv, dv ~ N(0, s_v^2), n ~ N(0, s_p^2).
template <class Matrix>
void set_start_covariance(Matrix& p, int position, int velocity, double sigma_p, double sigma_v, double tau) {
  const double sv2 = sigma_v * sigma_v;
  p.template block<3, 3>(position, position).diagonal().setConstant(sigma_p * sigma_p + tau * tau * sv2);
  p.template block<3, 3>(position, velocity).diagonal().setConstant(-tau * sv2);
  p.template block<3, 3>(velocity, position).diagonal().setConstant(-tau * sv2);
  p.template block<3, 3>(velocity, velocity).diagonal().setConstant(sv2);
}

}  // namespace

void StateEstimator::initialise_quad(std::size_t i, const MocapSample& sample, bool keep_velocity_and_biases) {
  QuadNode& node = quad_[i];
  if (!keep_velocity_and_biases || !node.valid) node.x = QuadNominal{};
  // Back from the sample's stamp to the node's, with the (kept or zero) velocity and the gyro.
  const double tau = sample.stamp - node.imu.stamp;
  node.x.position = sample.quad_position - node.x.velocity * tau;
  node.x.attitude =
      (sample.quad_attitude.normalized() * so3_exp(-(node.imu.angular_velocity - node.x.gyro_bias) * tau)).normalized();
  node.covariance.setZero();
  set_start_covariance(node.covariance, kPos, kVel, params_.mocap_position_sigma, params_.initial_velocity_sigma, tau);
  const double st = params_.mocap_attitude_sigma, sg = params_.initial_gyro_bias_sigma;
  const double sa = params_.initial_accel_bias_sigma;
  node.covariance.block<3, 3>(kAtt, kAtt).diagonal().setConstant(st * st);
  node.covariance.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(sg * sg);
  node.covariance.block<3, 3>(kAccelBias, kAccelBias).diagonal().setConstant(sa * sa);
  node.valid = true;
  quad_started_ = true;
  for (std::size_t k = i + 1; k < quad_.size(); ++k) propagate_quad_node(k);
}

void StateEstimator::initialise_payload(std::size_t j, const MocapSample& sample) {
  PayloadNode& node = payload_[j];
  // A restart keeps the mount estimate and its variance (the mount does not move with
  // the motion capture); the first start takes the nominal mount with mount_sigma.
  Eigen::Matrix3d mount_covariance = Eigen::Matrix3d::Identity() * (params_.mount_sigma * params_.mount_sigma);
  if (!node.valid) {
    node.x = PayloadNominal{};
    node.x.mount = params_.cable_mount;
    node.rate_offset.setZero();
    node.frame = cable_frame(-kUp);
  } else {
    mount_covariance = node.covariance.block<3, 3>(kCableMount, kCableMount);
  }
  const double tau = sample.stamp - node.imu.stamp;
  node.x.position = sample.payload_position - node.x.velocity * tau;
  node.covariance.setZero();
  set_start_covariance(node.covariance, kPayloadPos, kPayloadVel, params_.mocap_position_sigma,
                       params_.initial_velocity_sigma, tau);
  const double sb = params_.initial_cable_accel_bias_sigma;
  node.covariance.block<3, 3>(kCableBias, kCableBias).diagonal().setConstant(sb * sb);
  node.covariance.block<3, 3>(kCableMount, kCableMount) = mount_covariance;
  node.valid = true;
  payload_started_ = true;
  payload_settled_ = false;  // a (re)started filter settles again
}

void StateEstimator::refresh_payload_frame(std::size_t j) {
  PayloadNode& node = payload_[j];
  node.frame = payload_cable_frame(node.x, mount_at(node.imu.stamp).quad);
}

// The taut cable has the known length: l = |p_L - (p_Q + R r)| + n, n ~ N(0, s_l^2),
// at node j (the constraint holds at any time; the node's state was just corrected).
void StateEstimator::update_cable_length(std::size_t j) {
  PayloadNode& node = payload_[j];
  const double up_the_cable = node.imu.linear_acceleration.z() - node.x.accel_bias.z();
  if (params_.mount_sigma <= 0 || params_.cable_length_sigma <= 0 || !(up_the_cable > params_.taut_specific_force))
    return;
  const CableLengthModel model = cable_length_model(node.x, mount_at(node.imu.stamp).quad);
  if (model.length < kShortestCable) return;
  const Eigen::Matrix<double, 1, 12>& h = model.jacobian;
  const double noise = params_.cable_length_sigma * params_.cable_length_sigma;
  const Eigen::Matrix<double, 12, 1> ph = node.covariance * h.transpose();
  const double s = h.dot(ph.transpose()) + noise;
  const Eigen::Matrix<double, 12, 1> gain = ph / s;
  correct_payload<1>(node.x, node.covariance, gain, h, noise,
                     Eigen::Matrix<double, 1, 1>(params_.cable_length - model.length));
  ++counters_.cable_length_updates;
}

MocapVerdict StateEstimator::update_quad(const MocapSample& sample, double& distance2, long& node_index) {
  node_index = node_at_or_before(quad_, sample.stamp);
  if (node_index < 0 || sample.stamp - quad_[static_cast<std::size_t>(node_index)].imu.stamp > params_.imu_timeout) {
    ++counters_.out_of_window;
    return MocapVerdict::kOutOfWindow;
  }
  const std::size_t i = static_cast<std::size_t>(node_index);
  QuadNode& node = quad_[i];
  const double tau = sample.stamp - node.imu.stamp;
  const QuadMocapModel model = quad_mocap_model(node.x, node.imu, tau, params_.gravity);
  const Vector6d residual = quad_mocap_residual(model, sample.quad_position, sample.quad_attitude.normalized());
  const Eigen::Matrix<double, 6, 15>& h = model.jacobian;
  Vector6d noise;
  noise << Eigen::Vector3d::Constant(params_.mocap_position_sigma * params_.mocap_position_sigma),
      Eigen::Vector3d::Constant(params_.mocap_attitude_sigma * params_.mocap_attitude_sigma);
  const Eigen::Matrix<double, 15, 6> ph = node.covariance * h.transpose();
  Eigen::Matrix<double, 6, 6> s = h * ph;
  s.diagonal() += noise;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(s);
  distance2 = residual.dot(llt.solve(residual));
  if (!(distance2 <= params_.quad_gate)) {
    if (sample.stamp - last_quad_mocap_ > params_.mocap_timeout) {
      ++counters_.reinitialisations;
      last_quad_mocap_ = sample.stamp;
      initialise_quad(i, sample, true);
      return MocapVerdict::kReinitialised;
    }
    ++counters_.quad_rejected;
    return MocapVerdict::kRejected;
  }
  const Eigen::Matrix<double, 15, 6> gain = llt.solve(ph.transpose()).transpose();
  const Vector15d dx = gain * residual;
  // Joseph form: (I - K H) P (I - K H)^T + K N K^T
  Matrix15d a = Matrix15d::Identity();
  a.noalias() -= gain * h;
  Matrix15d p = a * node.covariance * a.transpose();
  p.noalias() += gain * noise.asDiagonal() * gain.transpose();
  node.x = boxplus(node.x, dx);
  // Reset: the attitude error is now about the corrected nominal.
  Matrix15d g = Matrix15d::Identity();
  g.block<3, 3>(kAtt, kAtt) -= 0.5 * skew(dx.segment<3>(kAtt));
  node.covariance.noalias() = g * p * g.transpose();
  symmetrise(node.covariance);
  last_quad_mocap_ = std::max(last_quad_mocap_, sample.stamp);
  ++counters_.quad_accepted;
  for (std::size_t k = i + 1; k < quad_.size(); ++k) propagate_quad_node(k);
  return MocapVerdict::kAccepted;
}

MocapVerdict StateEstimator::update_payload(const MocapSample& sample, double& distance2, long& node_index) {
  node_index = node_at_or_before(payload_, sample.stamp);
  if (node_index < 0 ||
      sample.stamp - payload_[static_cast<std::size_t>(node_index)].imu.stamp > params_.cable_imu_timeout) {
    ++counters_.out_of_window;
    return MocapVerdict::kOutOfWindow;
  }
  const std::size_t j = static_cast<std::size_t>(node_index);
  PayloadNode& node = payload_[j];
  const double tau = sample.stamp - node.imu.stamp;
  const PayloadMocapModel model =
      payload_mocap_model(node.x, mount_at(node.imu.stamp).quad, node.imu.linear_acceleration, tau, params_.gravity);
  const Eigen::Vector3d residual = sample.payload_position - model.position;
  const Eigen::Matrix<double, 3, 12>& h = model.jacobian;
  const double noise = params_.mocap_position_sigma * params_.mocap_position_sigma;
  const Eigen::Matrix<double, 12, 3> ph = node.covariance * h.transpose();
  Eigen::Matrix3d s = h * ph;
  s.diagonal().array() += noise;
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  distance2 = residual.dot(llt.solve(residual));
  if (!(distance2 <= params_.payload_gate)) {
    if (sample.stamp - last_payload_mocap_ > params_.mocap_timeout) {
      ++counters_.reinitialisations;
      last_payload_mocap_ = sample.stamp;
      initialise_payload(j, sample);
      return MocapVerdict::kReinitialised;
    }
    ++counters_.payload_rejected;
    return MocapVerdict::kRejected;
  }
  const Eigen::Matrix<double, 12, 3> gain = llt.solve(ph.transpose()).transpose();
  correct_payload<3>(node.x, node.covariance, gain, h, noise, residual);
  last_payload_mocap_ = std::max(last_payload_mocap_, sample.stamp);
  ++counters_.payload_accepted;
  update_cable_length(j);
  return MocapVerdict::kAccepted;
}

MocapResult StateEstimator::add_mocap(const MocapSample& sample) {
  ++counters_.mocap;
  MocapResult result;
  if (newest_mocap_ && !(sample.stamp > *newest_mocap_)) {
    ++counters_.out_of_order;
    result.quad = result.payload = MocapVerdict::kOutOfOrder;
    return result;
  }
  newest_mocap_ = sample.stamp;
  bool quad_changed = false, payload_changed = false;
  if (!quad_started_) {
    const long i = sample_at_or_before(quad_, sample.stamp);
    if (i >= 0 && sample.stamp - quad_[static_cast<std::size_t>(i)].imu.stamp <= params_.imu_timeout) {
      initialise_quad(static_cast<std::size_t>(i), sample, false);
      last_quad_mocap_ = sample.stamp;
      result.quad = MocapVerdict::kInitialised;
      quad_changed = true;
    } else if (i < 0 && !quad_.empty()) {  // older than every IMU sample kept
      ++counters_.out_of_window;
      result.quad = MocapVerdict::kOutOfWindow;
    }
  } else {
    long i = -1;
    result.quad = update_quad(sample, result.quad_distance2, i);
    quad_changed = result.quad == MocapVerdict::kAccepted || result.quad == MocapVerdict::kReinitialised;
  }
  long started_at = -1;  // the payload node of an initialisation
  if (quad_started_ && !payload_started_) {
    const long j = sample_at_or_before(payload_, sample.stamp);
    if (j >= 0 && sample.stamp - payload_[static_cast<std::size_t>(j)].imu.stamp <= params_.cable_imu_timeout) {
      initialise_payload(static_cast<std::size_t>(j), sample);
      started_at = j;
      last_payload_mocap_ = sample.stamp;
      result.payload = MocapVerdict::kInitialised;
      payload_changed = true;
    }
  } else if (payload_started_) {
    long j = -1;
    result.payload = update_payload(sample, result.payload_distance2, j);
    payload_changed = result.payload == MocapVerdict::kAccepted || result.payload == MocapVerdict::kReinitialised;
  }
  // The payload nodes after the sample depend on the quadrotor's (the mount) and on
  // the payload node it corrected: propagate them again.
  if (payload_started_ && (quad_changed || payload_changed)) {
    const long j = started_at >= 0 ? started_at : node_at_or_before(payload_, sample.stamp);
    if (j >= 0) {
      refresh_payload_frame(static_cast<std::size_t>(j));
      for (std::size_t k = static_cast<std::size_t>(j) + 1; k < payload_.size(); ++k) propagate_payload_node(k);
    }
  }
  // Settling is a start's: once the filter has learnt its bias and mount it stays
  // settled until it starts again. The sigma also grows with the cable accelerometer's
  // reading (through J), so a payload pushed hard in flight would otherwise have its
  // state withheld exactly when the controllers need it.
  if (payload_started_ && !payload_settled_ && payload_acceleration_sigma() <= params_.payload_settle_sigma)
    payload_settled_ = true;
  return result;
}

std::optional<VehicleStateEstimate> StateEstimator::latest() const {
  if (!quad_started_ || !payload_started_ || quad_.empty() || !quad_.back().valid || payload_.empty() ||
      !payload_.back().valid)
    return std::nullopt;
  const QuadNode& q = quad_.back();
  const PayloadNode& l = payload_.back();
  const double g = params_.gravity;
  VehicleStateEstimate e;
  e.stamp = q.imu.stamp;
  const Eigen::Matrix3d r = q.x.attitude.toRotationMatrix();
  e.quad_position = q.x.position;
  e.quad_velocity = q.x.velocity;
  e.quad_attitude = q.x.attitude;
  e.quad_body_rates = q.imu.angular_velocity - q.x.gyro_bias;
  e.quad_acceleration = r * (q.imu.linear_acceleration - q.x.accel_bias) - g * kUp;
  // Payload from its newest node to the quadrotor's stamp.
  const double tau = e.stamp - l.imu.stamp;
  e.payload_acceleration = payload_acceleration(l.frame, l.imu.linear_acceleration, l.x.accel_bias, g);
  e.payload_position = l.x.position + l.x.velocity * tau + 0.5 * tau * tau * e.payload_acceleration;
  e.payload_velocity = l.x.velocity + tau * e.payload_acceleration;
  // Cable from the nominal mount.
  const Eigen::Vector3d mount = e.quad_position + r * params_.cable_mount;
  const Eigen::Vector3d mount_velocity = e.quad_velocity + r * e.quad_body_rates.cross(params_.cable_mount);
  const Eigen::Vector3d d = e.payload_position - mount;
  const double length = std::max(d.norm(), 1e-9);
  e.cable_direction = d / length;
  const Eigen::Vector3d& rho = e.cable_direction;
  const Eigen::Vector3d d_dot = e.payload_velocity - mount_velocity;
  if (params_.cable_rate_blend_time > 0) {
    const Eigen::Vector3d true_cable = e.payload_position - (e.quad_position + r * l.x.mount);
    e.cable_direction_rate = nominal_cable_rate_from_gyro(l.frame * l.imu.angular_velocity, true_cable, d, r,
                                                    e.quad_body_rates, l.x.mount - params_.cable_mount) +
                             l.rate_offset;
    e.cable_direction_rate -= rho * rho.dot(e.cable_direction_rate);
  } else {
    e.cable_direction_rate = (d_dot - rho * rho.dot(d_dot)) / length;
  }
  e.gyro_bias = q.x.gyro_bias;
  e.accel_bias = q.x.accel_bias;
  e.cable_accel_bias = l.x.accel_bias;
  e.cable_mount = l.x.mount;
  return e;
}

Health StateEstimator::health(double now) const {
  Health h;
  h.initialised = quad_started_ && payload_started_;
  h.imu_fresh = !quad_.empty() && now - quad_.back().imu.stamp <= params_.imu_timeout;
  h.cable_imu_fresh = !payload_.empty() && now - payload_.back().imu.stamp <= params_.cable_imu_timeout;
  h.quad_mocap_fresh = quad_started_ && now - last_quad_mocap_ <= params_.mocap_timeout;
  h.payload_mocap_fresh = payload_started_ && now - last_payload_mocap_ <= params_.mocap_timeout;
  if (const std::optional<VehicleStateEstimate> e = latest()) {
    const Eigen::Vector3d d = e->payload_position - (e->quad_position + e->quad_attitude * params_.cable_mount);
    h.cable_geometry = d.norm() > 0.5 * params_.cable_length;
    h.payload_settled = payload_settled_;
  }
  return h;
}

// a_L = C(d) (f_c - b_c) - g e_z with d = p_L - (p_Q + R r): its error
// da = J dp_L - C db_c - J R dr (J = d(C f')/d d), so Sigma_a = A P A^T with
// A = [J  0  -C  -J R], at the newest payload node.
double StateEstimator::payload_acceleration_sigma() const {
  if (payload_.empty() || !payload_.back().valid || !quad_started_) return std::numeric_limits<double>::infinity();
  const PayloadNode& node = payload_.back();
  const QuadPose quad = mount_at(node.imu.stamp).quad;
  const Eigen::Vector3d d = cable_vector(node.x.position, quad, node.x.mount);
  Eigen::Matrix<double, 3, 12> a = Eigen::Matrix<double, 3, 12>::Zero();
  a.block<3, 3>(0, kCableBias) = -node.frame;
  if (d.norm() >= kShortestCable) {
    const Eigen::Matrix3d j = cable_frame_jacobian(d, node.imu.linear_acceleration - node.x.accel_bias);
    a.block<3, 3>(0, kPayloadPos) = j;
    a.block<3, 3>(0, kCableMount) = -j * quad.rotation;
  }
  const Eigen::Matrix<double, 3, 12> ap = a * node.covariance;
  return std::sqrt(std::max(0.0, (ap * a.transpose()).trace()));
}

const Matrix15d& StateEstimator::quad_covariance() const {
  static const Matrix15d zero = Matrix15d::Zero();
  return quad_.empty() || !quad_.back().valid ? zero : quad_.back().covariance;
}

const Matrix12d& StateEstimator::payload_covariance() const {
  static const Matrix12d zero = Matrix12d::Zero();
  return payload_.empty() || !payload_.back().valid ? zero : payload_.back().covariance;
}

}  // namespace autotrans::state_estimator
