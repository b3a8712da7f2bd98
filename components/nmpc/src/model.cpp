#include "autotrans/nmpc/model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace autotrans::nmpc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Matrix34 = Eigen::Matrix<double, 3, 4>;

// R(q) e_z for q = (w, x, y, z): third column of the rotation matrix.
Vector3d thrust_axis(const Vector4d& q) {
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  return {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
}

// d (R(q) e_z) / dq, columns w, x, y, z.
Matrix34 thrust_axis_jacobian(const Vector4d& q) {
  const double w = q(0), x = q(1), y = q(2), z = q(3);
  Matrix34 j;
  j << 2 * y, 2 * z, 2 * w, 2 * x,  //
      -2 * x, -2 * w, 2 * z, 2 * y,   //
      0, -4 * x, -4 * y, 0;
  return j;
}

Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Hamilton product p (x) q on (w, x, y, z) coefficients.
Vector4d quaternion_product(const Vector4d& p, const Vector4d& q) {
  Vector4d r;
  r(0) = p(0) * q(0) - p.tail<3>().dot(q.tail<3>());
  r.tail<3>() = p(0) * q.tail<3>() + q(0) * p.tail<3>() + p.tail<3>().cross(q.tail<3>());
  return r;
}

Vector4d conjugate(const Vector4d& q) { return {q(0), -q(1), -q(2), -q(3)}; }

void check_positive(double value, const char* field) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("ModelParams.") + field + " must be positive and finite");
}

// Writes J * M into out for the model Jacobian J of `linearize`, using its block
// sparsity: position and cable-direction rows copy velocity rows of M, the three
// acceleration rows only read rho, rho_dot and q (state 12..21), q_dot only q.
template <int Cols>
void jacobian_product(const StateJacobian& j, const Eigen::Matrix<double, kStateSize, Cols>& m,
                      Eigen::Matrix<double, kStateSize, Cols>& out) {
  using namespace index;
  out.template middleRows<3>(kQuadPosition) = m.template middleRows<3>(kQuadVelocity);
  out.template middleRows<3>(kPayloadPosition) = m.template middleRows<3>(kPayloadVelocity);
  out.template middleRows<3>(kCableDirection) = m.template middleRows<3>(kCableRate);
  out.template middleRows<6>(kQuadVelocity).noalias() =
      j.template block<6, 10>(kQuadVelocity, kCableDirection) * m.template middleRows<10>(kCableDirection);
  out.template middleRows<3>(kCableRate).noalias() =
      j.template block<3, 10>(kCableRate, kCableDirection) * m.template middleRows<10>(kCableDirection);
  out.template middleRows<4>(kAttitude).noalias() =
      j.template block<4, 4>(kAttitude, kAttitude) * m.template middleRows<4>(kAttitude);
}

}  // namespace

void ModelParams::validate() const {
  check_positive(quad_mass, "quad_mass");
  check_positive(payload_mass, "payload_mass");
  check_positive(cable_length, "cable_length");
  check_positive(gravity, "gravity");
}

PayloadModel::PayloadModel(const ModelParams& params) : params_(params) { params_.validate(); }

Accelerations PayloadModel::accelerations(const State& x, const Input& u, const ExternalForces& forces) const {
  using namespace index;
  const double m_q = params_.quad_mass, m_l = params_.payload_mass, l = params_.cable_length;
  const double reduced_mass = m_q * m_l / (m_q + m_l);
  const Vector3d rho = x.segment<3>(kCableDirection), rho_dot = x.segment<3>(kCableRate);
  const Vector3d thrust_force = u(kThrust) * thrust_axis(x.segment<4>(kAttitude));
  const Vector3d gravity(0, 0, -params_.gravity);
  // D = f_L/m_L - (f R e_z + f_Q)/m_Q (gravity cancels in the difference).
  const Vector3d d = forces.on_payload / m_l - (thrust_force + forces.on_quad) / m_q;
  Accelerations acc;
  acc.tension = reduced_mass * (l * rho_dot.squaredNorm() + rho.dot(d));
  acc.quad = (thrust_force + forces.on_quad + acc.tension * rho) / m_q + gravity;
  acc.payload = (forces.on_payload - acc.tension * rho) / m_l + gravity;
  acc.cable = (d - rho.dot(d) * rho) / l - rho_dot.squaredNorm() * rho;
  return acc;
}

State PayloadModel::derivative(const State& x, const Input& u, const ExternalForces& forces) const {
  State x_dot;
  linearize(x, u, forces, &x_dot, nullptr, nullptr);
  return x_dot;
}

void PayloadModel::linearize(const State& x, const Input& u, const ExternalForces& forces, State* x_dot,
                             StateJacobian* a, InputJacobian* b) const {
  using namespace index;
  const Accelerations acc = accelerations(x, u, forces);
  const Vector4d q = x.segment<4>(kAttitude);
  const Vector3d omega = u.segment<3>(kBodyRates);
  if (x_dot) {
    x_dot->segment<3>(kQuadPosition) = x.segment<3>(kQuadVelocity);
    x_dot->segment<3>(kPayloadPosition) = x.segment<3>(kPayloadVelocity);
    x_dot->segment<3>(kQuadVelocity) = acc.quad;
    x_dot->segment<3>(kPayloadVelocity) = acc.payload;
    x_dot->segment<3>(kCableDirection) = x.segment<3>(kCableRate);
    x_dot->segment<3>(kCableRate) = acc.cable;
    // q_dot = 1/2 q (x) (0, omega)
    x_dot->segment<4>(kAttitude) = 0.5 * quaternion_product(q, Vector4d(0, omega.x(), omega.y(), omega.z()));
  }
  if (!a && !b) return;

  const double m_q = params_.quad_mass, m_l = params_.payload_mass, l = params_.cable_length;
  const double reduced_mass = m_q * m_l / (m_q + m_l);
  const double thrust = u(kThrust);
  const Vector3d rho = x.segment<3>(kCableDirection), rho_dot = x.segment<3>(kCableRate);
  const Vector3d axis = thrust_axis(q);
  const Matrix34 axis_dq = thrust_axis_jacobian(q);
  const Vector3d d = forces.on_payload / m_l - (thrust * axis + forces.on_quad) / m_q;
  const Matrix34 d_dq = -(thrust / m_q) * axis_dq;
  const Vector3d d_df = -axis / m_q;
  // Tension T = mu (l |rho_dot|^2 + rho . D) and its partials.
  const Eigen::RowVector3d t_drho = reduced_mass * d.transpose();
  const Eigen::RowVector3d t_drho_dot = 2 * reduced_mass * l * rho_dot.transpose();
  const Eigen::RowVector4d t_dq = reduced_mass * rho.transpose() * d_dq;
  const double t_df = reduced_mass * rho.dot(d_df);
  const Matrix3d tangent = Matrix3d::Identity() - rho * rho.transpose();
  const double tension = acc.tension;

  if (a) {
    a->setZero();
    a->block<3, 3>(kQuadPosition, kQuadVelocity).setIdentity();
    a->block<3, 3>(kPayloadPosition, kPayloadVelocity).setIdentity();
    a->block<3, 3>(kCableDirection, kCableRate).setIdentity();
    // a_Q = (f R e_z + f_Q + T rho)/m_Q - g e_z
    a->block<3, 3>(kQuadVelocity, kCableDirection) = (rho * t_drho + tension * Matrix3d::Identity()) / m_q;
    a->block<3, 3>(kQuadVelocity, kCableRate) = rho * t_drho_dot / m_q;
    a->block<3, 4>(kQuadVelocity, kAttitude) = (thrust * axis_dq + rho * t_dq) / m_q;
    // a_L = (f_L - T rho)/m_L - g e_z
    a->block<3, 3>(kPayloadVelocity, kCableDirection) = -(rho * t_drho + tension * Matrix3d::Identity()) / m_l;
    a->block<3, 3>(kPayloadVelocity, kCableRate) = -rho * t_drho_dot / m_l;
    a->block<3, 4>(kPayloadVelocity, kAttitude) = -rho * t_dq / m_l;
    // rho_ddot = (D - (rho . D) rho)/l - |rho_dot|^2 rho
    a->block<3, 3>(kCableRate, kCableDirection) =
        -(rho.dot(d) * Matrix3d::Identity() + rho * d.transpose()) / l - rho_dot.squaredNorm() * Matrix3d::Identity();
    a->block<3, 3>(kCableRate, kCableRate) = -2 * rho * rho_dot.transpose();
    a->block<3, 4>(kCableRate, kAttitude) = tangent * d_dq / l;
    // d/dq [1/2 q (x) (0, omega)] = 1/2 [0, -omega^T; omega, -[omega]x]
    Eigen::Matrix4d q_dq;
    q_dq(0, 0) = 0;
    q_dq.block<1, 3>(0, 1) = -omega.transpose();
    q_dq.block<3, 1>(1, 0) = omega;
    q_dq.block<3, 3>(1, 1) = -skew(omega);
    a->block<4, 4>(kAttitude, kAttitude) = 0.5 * q_dq;
  }
  if (b) {
    b->setZero();
    b->block<3, 1>(kQuadVelocity, kThrust) = (axis + rho * t_df) / m_q;
    b->block<3, 1>(kPayloadVelocity, kThrust) = -rho * t_df / m_l;
    b->block<3, 1>(kCableRate, kThrust) = tangent * d_df / l;
    // d/domega [1/2 q (x) (0, omega)] = 1/2 [-q_v^T; q_w I + [q_v]x]
    b->block<1, 3>(kAttitude, kBodyRates) = -0.5 * q.tail<3>().transpose();
    b->block<3, 3>(kAttitude + 1, kBodyRates) = 0.5 * (q(0) * Matrix3d::Identity() + skew(q.tail<3>()));
  }
}

State PayloadModel::rk4_step(const State& x, const Input& u, const ExternalForces& forces, double dt) const {
  const State k1 = derivative(x, u, forces);
  const State k2 = derivative(x + 0.5 * dt * k1, u, forces);
  const State k3 = derivative(x + 0.5 * dt * k2, u, forces);
  const State k4 = derivative(x + dt * k3, u, forces);
  return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

void PayloadModel::rk4_step_with_sensitivities(const State& x, const Input& u, const ExternalForces& forces,
                                               double dt, State* next, StateJacobian* a, InputJacobian* b) const {
  // Sensitivity of a stage point with respect to [x, u]: S = d x_i / d[x u], 22 x 26.
  using Sensitivity = Eigen::Matrix<double, kStateSize, kStateSize + kInputSize>;
  Sensitivity stage_point = Sensitivity::Zero();
  stage_point.leftCols<kStateSize>().setIdentity();
  const Sensitivity identity = stage_point;
  Sensitivity slope, sum = Sensitivity::Zero();
  State stage_x = x, k, k_sum = State::Zero();
  StateJacobian ja;
  InputJacobian jb;
  // Stage weights and offsets of classical RK4: k_i = f(x + c_i dt k_{i-1}).
  constexpr double kWeight[4] = {1, 2, 2, 1};
  constexpr double kNextOffset[4] = {0.5, 0.5, 1, 0};
  for (int i = 0; i < 4; ++i) {
    linearize(stage_x, u, forces, &k, &ja, &jb);
    // dk_i/d[x u] = A(x_i) S_i + [0 B(x_i)]
    jacobian_product<kStateSize + kInputSize>(ja, stage_point, slope);
    slope.rightCols<kInputSize>() += jb;
    k_sum += kWeight[i] * k;
    sum += kWeight[i] * slope;
    if (i < 3) {
      stage_x = x + kNextOffset[i] * dt * k;
      stage_point = identity + kNextOffset[i] * dt * slope;
    }
  }
  if (next) *next = x + dt / 6 * k_sum;
  if (a) *a = StateJacobian::Identity() + dt / 6 * sum.leftCols<kStateSize>();
  if (b) *b = dt / 6 * sum.rightCols<kInputSize>();
}

State PayloadModel::hover_state(const Eigen::Vector3d& payload_position, double yaw) const {
  using namespace index;
  State x = State::Zero();
  x.segment<3>(kPayloadPosition) = payload_position;
  x.segment<3>(kQuadPosition) = payload_position + Vector3d(0, 0, params_.cable_length);
  x.segment<3>(kCableDirection) = Vector3d(0, 0, -1);
  x.segment<4>(kAttitude) = Vector4d(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2));
  return x;
}

Input PayloadModel::hover_input() const {
  Input u = Input::Zero();
  u(index::kThrust) = (params_.quad_mass + params_.payload_mass) * params_.gravity;
  return u;
}

ErrorState state_difference(const State& a, const State& b) {
  using namespace index;
  ErrorState d;
  d.head<kAttitude>() = a.head<kAttitude>() - b.head<kAttitude>();
  const Vector4d error = quaternion_product(conjugate(b.segment<4>(kAttitude)), a.segment<4>(kAttitude));
  d.segment<3>(kAttitude) = (error(0) < 0 ? -2.0 : 2.0) * error.tail<3>();
  return d;
}

State state_retract(const State& b, const ErrorState& delta) {
  using namespace index;
  State x;
  x.head<kAttitude>() = b.head<kAttitude>() + delta.head<kAttitude>();
  const Vector3d half = 0.5 * delta.segment<3>(kAttitude);
  const double half_sq = half.squaredNorm();
  // Beyond |theta| = 2 the increment is the pure-vector quaternion along theta.
  const Vector4d increment = half_sq < 1 ? Vector4d(std::sqrt(1 - half_sq), half.x(), half.y(), half.z())
                                         : Vector4d(0, half.x(), half.y(), half.z()) / std::sqrt(half_sq);
  x.segment<4>(kAttitude) = quaternion_product(b.segment<4>(kAttitude), increment);
  return x;
}

Eigen::Matrix<double, 4, 3> attitude_retract_jacobian(const Vector4d& q_b) {
  // Columns: 1/2 q_b (x) (0, e_i) = 1/2 (-v_i, w e_i + v x e_i).
  Eigen::Matrix<double, 4, 3> j;
  j.row(0) = -0.5 * q_b.tail<3>().transpose();
  j.bottomRows<3>() = 0.5 * (q_b(0) * Matrix3d::Identity() + skew(q_b.tail<3>()));
  return j;
}

Matrix34 attitude_difference_jacobian(const Vector4d& q_a, const Vector4d& q_b) {
  // theta = 2 s vec(p (x) q_a), p = q_b^*: d vec(p (x) q)/dq = [p_v, p_w I + [p_v]x].
  const Vector4d p = conjugate(q_b);
  const double sign = quaternion_product(p, q_a)(0) < 0 ? -2.0 : 2.0;
  Matrix34 j;
  j.col(0) = p.tail<3>();
  j.rightCols<3>() = p(0) * Matrix3d::Identity() + skew(p.tail<3>());
  return sign * j;
}

}  // namespace autotrans::nmpc
