#include "autotrans/state_estimator/error_state.hpp"

#include <cmath>

#include "autotrans/state_estimator/cable_frame.hpp"

namespace autotrans::state_estimator {

namespace {
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(),  //
      v.z(), 0, -v.x(),   //
      -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond so3_exp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  double real, imaginary_scale;  // q = (real, imaginary_scale * phi)
  if (angle < 1e-6) {
    // cos(a/2) and sin(a/2)/a to fourth order
    const double a2 = angle * angle;
    real = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    imaginary_scale = 0.5 - a2 / 48.0;
  } else {
    real = std::cos(0.5 * angle);
    imaginary_scale = std::sin(0.5 * angle) / angle;
  }
  return Eigen::Quaterniond(real, imaginary_scale * phi.x(), imaginary_scale * phi.y(), imaginary_scale * phi.z());
}

Eigen::Vector3d so3_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() *= -1.0;  // the shorter of the two rotations
  const double sine_half = q.vec().norm();
  if (sine_half < 1e-9) return (2.0 / q.w()) * q.vec();  // angle = 2 asin(s) ~ 2 s / w
  const double angle = 2.0 * std::atan2(sine_half, q.w());
  return (angle / sine_half) * q.vec();
}

Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  double c1, c2;  // J_r = I - c1 [phi]x + c2 [phi]x^2
  if (angle < 1e-4) {
    const double a2 = angle * angle;
    c1 = 0.5 - a2 / 24.0;
    c2 = 1.0 / 6.0 - a2 / 120.0;
  } else {
    c1 = (1.0 - std::cos(angle)) / (angle * angle);
    c2 = (angle - std::sin(angle)) / (angle * angle * angle);
  }
  return Eigen::Matrix3d::Identity() - c1 * k + c2 * k * k;
}

QuadNominal boxplus(const QuadNominal& x, const Vector15d& dx) {
  QuadNominal y;
  y.position = x.position + dx.segment<3>(kPos);
  y.velocity = x.velocity + dx.segment<3>(kVel);
  y.attitude = (x.attitude * so3_exp(dx.segment<3>(kAtt))).normalized();
  y.gyro_bias = x.gyro_bias + dx.segment<3>(kGyroBias);
  y.accel_bias = x.accel_bias + dx.segment<3>(kAccelBias);
  return y;
}

Vector15d boxminus(const QuadNominal& a, const QuadNominal& b) {
  Vector15d dx;
  dx.segment<3>(kPos) = a.position - b.position;
  dx.segment<3>(kVel) = a.velocity - b.velocity;
  dx.segment<3>(kAtt) = so3_log(b.attitude.conjugate() * a.attitude);
  dx.segment<3>(kGyroBias) = a.gyro_bias - b.gyro_bias;
  dx.segment<3>(kAccelBias) = a.accel_bias - b.accel_bias;
  return dx;
}

QuadNominal propagate_quad(const QuadNominal& x, const ImuSample& u0, const ImuSample& u1, double gravity,
                           Matrix15d* jacobian) {
  const double dt = u1.stamp - u0.stamp;
  const Eigen::Vector3d rate = 0.5 * (u0.angular_velocity + u1.angular_velocity) - x.gyro_bias;
  const Eigen::Vector3d phi = rate * dt;
  const Eigen::Quaterniond turn = so3_exp(phi);
  const Eigen::Matrix3d r0 = x.attitude.toRotationMatrix();
  QuadNominal y;
  y.attitude = (x.attitude * turn).normalized();
  const Eigen::Matrix3d r1 = y.attitude.toRotationMatrix();
  const Eigen::Vector3d a0 = u0.linear_acceleration - x.accel_bias;
  const Eigen::Vector3d a1 = u1.linear_acceleration - x.accel_bias;
  const Eigen::Vector3d world0 = r0 * a0, world1 = r1 * a1;
  y.velocity = x.velocity + 0.5 * dt * (world0 + world1) - gravity * dt * kUp;
  y.position = x.position + x.velocity * dt + dt * dt * (world0 / 3.0 + world1 / 6.0) - 0.5 * gravity * dt * dt * kUp;
  y.gyro_bias = x.gyro_bias;
  y.accel_bias = x.accel_bias;
  if (jacobian) {
    Matrix15d& f = *jacobian;
    f.setIdentity();
    const Eigen::Matrix3d turn_t = turn.toRotationMatrix().transpose();
    const Eigen::Matrix3d jr_dt = so3_right_jacobian(phi) * dt;
    const Eigen::Matrix3d lever0 = r0 * skew(a0), lever1 = r1 * skew(a1);
    // dtheta1 = Exp(phi)^T dtheta0 - J_r dt db_g
    f.block<3, 3>(kAtt, kAtt) = turn_t;
    f.block<3, 3>(kAtt, kGyroBias) = -jr_dt;
    // dv1 = dv0 - dt/2 (lever0 dtheta0 + lever1 dtheta1 + (R0 + R1) db_a)
    f.block<3, 3>(kVel, kAtt) = -0.5 * dt * (lever0 + lever1 * turn_t);
    f.block<3, 3>(kVel, kGyroBias) = 0.5 * dt * lever1 * jr_dt;
    f.block<3, 3>(kVel, kAccelBias) = -0.5 * dt * (r0 + r1);
    // dp1 = dp0 + dt dv0 - dt^2 (lever0 dtheta0 / 3 + lever1 dtheta1 / 6 + (R0/3 + R1/6) db_a)
    f.block<3, 3>(kPos, kVel) = dt * Eigen::Matrix3d::Identity();
    f.block<3, 3>(kPos, kAtt) = -dt * dt * (lever0 / 3.0 + lever1 * turn_t / 6.0);
    f.block<3, 3>(kPos, kGyroBias) = dt * dt / 6.0 * lever1 * jr_dt;
    f.block<3, 3>(kPos, kAccelBias) = -dt * dt * (r0 / 3.0 + r1 / 6.0);
  }
  return y;
}

namespace {

// White acceleration of density s entering the velocity: the exact discretisation.
template <class Matrix>
void add_white_acceleration(Matrix& p, int position, int velocity, double dt, double density) {
  const double s2 = density * density;
  p.template block<3, 3>(position, position).diagonal().array() += s2 * dt * dt * dt / 3.0;
  p.template block<3, 3>(position, velocity).diagonal().array() += s2 * dt * dt / 2.0;
  p.template block<3, 3>(velocity, position).diagonal().array() += s2 * dt * dt / 2.0;
  p.template block<3, 3>(velocity, velocity).diagonal().array() += s2 * dt;
}

}  // namespace

void add_quad_process_noise(Matrix15d& covariance, double dt, const ImuNoiseDensities& noise) {
  add_white_acceleration(covariance, kPos, kVel, dt, noise.accel_noise_density);
  covariance.block<3, 3>(kAtt, kAtt).diagonal().array() += noise.gyro_noise_density * noise.gyro_noise_density * dt;
  covariance.block<3, 3>(kGyroBias, kGyroBias).diagonal().array() += noise.gyro_bias_walk * noise.gyro_bias_walk * dt;
  covariance.block<3, 3>(kAccelBias, kAccelBias).diagonal().array() +=
      noise.accel_bias_walk * noise.accel_bias_walk * dt;
}

QuadMocapModel quad_mocap_model(const QuadNominal& x, const ImuSample& u, double tau, double gravity) {
  const Eigen::Matrix3d r = x.attitude.toRotationMatrix();
  const Eigen::Vector3d body_acceleration = u.linear_acceleration - x.accel_bias;
  const Eigen::Vector3d phi = (u.angular_velocity - x.gyro_bias) * tau;
  const Eigen::Quaterniond turn = so3_exp(phi);
  QuadMocapModel m;
  m.position = x.position + x.velocity * tau + 0.5 * tau * tau * (r * body_acceleration - gravity * kUp);
  m.attitude = (x.attitude * turn).normalized();
  m.jacobian.setZero();
  m.jacobian.block<3, 3>(0, kPos).setIdentity();
  m.jacobian.block<3, 3>(0, kVel) = tau * Eigen::Matrix3d::Identity();
  m.jacobian.block<3, 3>(0, kAtt) = -0.5 * tau * tau * r * skew(body_acceleration);
  m.jacobian.block<3, 3>(0, kAccelBias) = -0.5 * tau * tau * r;
  m.jacobian.block<3, 3>(3, kAtt) = turn.toRotationMatrix().transpose();
  m.jacobian.block<3, 3>(3, kGyroBias) = -tau * so3_right_jacobian(phi);
  return m;
}

Vector6d quad_mocap_residual(const QuadMocapModel& model, const Eigen::Vector3d& position,
                             const Eigen::Quaterniond& attitude) {
  Vector6d r;
  r.head<3>() = position - model.position;
  r.tail<3>() = so3_log(model.attitude.conjugate() * attitude);
  return r;
}

namespace {

// The cable frame C of d and, if wanted, J = d(C f')/d d (zero for a cable without direction).
Eigen::Matrix3d frame_and_jacobian(const Eigen::Vector3d& d, const Eigen::Vector3d& f, Eigen::Matrix3d* jacobian) {
  if (d.norm() < kShortestCable) {
    if (jacobian) jacobian->setZero();
    return cable_frame(-kUp);
  }
  if (jacobian) *jacobian = cable_frame_jacobian(d, f);
  return cable_frame(d);
}

}  // namespace

Eigen::Matrix3d payload_cable_frame(const PayloadNominal& x, const QuadPose& quad) {
  return frame_and_jacobian(cable_vector(x.position, quad, x.mount), Eigen::Vector3d::Zero(), nullptr);
}

PayloadNominal propagate_payload(const PayloadNominal& x, const QuadPose& quad0, const Eigen::Vector3d& specific_force0,
                                 const QuadPose& quad1, const Eigen::Vector3d& specific_force1, double dt,
                                 double gravity, Matrix12d* jacobian) {
  const Eigen::Vector3d f0 = specific_force0 - x.accel_bias, f1 = specific_force1 - x.accel_bias;
  Eigen::Matrix3d j0, j1;
  const Eigen::Matrix3d c0 = frame_and_jacobian(cable_vector(x.position, quad0, x.mount), f0, jacobian ? &j0 : nullptr);
  const Eigen::Vector3d a0 = c0 * f0 - gravity * kUp;
  const Eigen::Vector3d predicted = x.position + x.velocity * dt + 0.5 * dt * dt * a0;
  const Eigen::Matrix3d c1 = frame_and_jacobian(cable_vector(predicted, quad1, x.mount), f1, jacobian ? &j1 : nullptr);
  const Eigen::Vector3d a1 = c1 * f1 - gravity * kUp;
  PayloadNominal y;
  y.velocity = x.velocity + 0.5 * dt * (a0 + a1);
  y.position = x.position + x.velocity * dt + dt * dt * (a0 / 3.0 + a1 / 6.0);
  y.accel_bias = x.accel_bias;
  y.mount = x.mount;
  if (jacobian) {
    // Rows of a0, the predicted position and a1 with respect to (dp, dv, db_c, dr).
    using Rows = Eigen::Matrix<double, 3, 12>;
    Rows da0 = Rows::Zero();
    da0.block<3, 3>(0, kPayloadPos) = j0;
    da0.block<3, 3>(0, kCableBias) = -c0;
    da0.block<3, 3>(0, kCableMount) = -j0 * quad0.rotation;
    Rows dpredicted = 0.5 * dt * dt * da0;
    dpredicted.block<3, 3>(0, kPayloadPos).diagonal().array() += 1.0;
    dpredicted.block<3, 3>(0, kPayloadVel).diagonal().array() += dt;
    Rows da1 = j1 * dpredicted;
    da1.block<3, 3>(0, kCableBias) -= c1;
    da1.block<3, 3>(0, kCableMount) -= j1 * quad1.rotation;
    Matrix12d& f = *jacobian;
    f.setIdentity();
    f.block<3, 12>(kPayloadVel, 0) += 0.5 * dt * (da0 + da1);
    f.block<3, 12>(kPayloadPos, 0) += dt * dt * (da0 / 3.0 + da1 / 6.0);
    f.block<3, 3>(kPayloadPos, kPayloadVel).diagonal().array() += dt;
  }
  return y;
}

void add_payload_process_noise(Matrix12d& covariance, double dt, double accel_noise_density,
                               double accel_bias_walk) {
  add_white_acceleration(covariance, kPayloadPos, kPayloadVel, dt, accel_noise_density);
  covariance.block<3, 3>(kCableBias, kCableBias).diagonal().array() += accel_bias_walk * accel_bias_walk * dt;
}

PayloadMocapModel payload_mocap_model(const PayloadNominal& x, const QuadPose& quad,
                                      const Eigen::Vector3d& specific_force, double tau, double gravity) {
  const Eigen::Vector3d f = specific_force - x.accel_bias;
  Eigen::Matrix3d j;
  const Eigen::Matrix3d c = frame_and_jacobian(cable_vector(x.position, quad, x.mount), f, &j);
  PayloadMocapModel m;
  m.position = x.position + x.velocity * tau + 0.5 * tau * tau * (c * f - gravity * kUp);
  const double h = 0.5 * tau * tau;
  m.jacobian.setZero();
  m.jacobian.block<3, 3>(0, kPayloadPos) = Eigen::Matrix3d::Identity() + h * j;
  m.jacobian.block<3, 3>(0, kPayloadVel) = tau * Eigen::Matrix3d::Identity();
  m.jacobian.block<3, 3>(0, kCableBias) = -h * c;
  m.jacobian.block<3, 3>(0, kCableMount) = -h * j * quad.rotation;
  return m;
}

Eigen::Vector3d nominal_cable_rate_from_gyro(const Eigen::Vector3d& cable_rate_world, const Eigen::Vector3d& true_cable,
                                             const Eigen::Vector3d& nominal_cable, const Eigen::Matrix3d& rotation,
                                             const Eigen::Vector3d& body_rates, const Eigen::Vector3d& mount_offset) {
  const double length = nominal_cable.norm();
  const Eigen::Vector3d rho = nominal_cable / length;
  const Eigen::Vector3d d_dot = cable_rate_world.cross(true_cable) + rotation * body_rates.cross(mount_offset);
  return (d_dot - rho * rho.dot(d_dot)) / length;
}

CableLengthModel cable_length_model(const PayloadNominal& x, const QuadPose& quad) {
  const Eigen::Vector3d d = cable_vector(x.position, quad, x.mount);
  CableLengthModel m;
  m.length = d.norm();
  m.jacobian.setZero();
  if (m.length < kShortestCable) return m;
  const Eigen::Vector3d rho = d / m.length;
  m.jacobian.block<1, 3>(0, kPayloadPos) = rho.transpose();
  m.jacobian.block<1, 3>(0, kCableMount) = -rho.transpose() * quad.rotation;
  return m;
}

}  // namespace autotrans::state_estimator
