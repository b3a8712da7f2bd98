// The models of error_state.hpp and the cable frame: agreement with the simulator's
// cable frame, exactness of the IMU propagation on motions with a known solution,
// and the analytic Jacobians against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>

#include "autotrans/sim/simulator.hpp"
#include "autotrans/state_estimator/cable_frame.hpp"
#include "autotrans/state_estimator/error_state.hpp"

using namespace autotrans::state_estimator;

namespace {

std::mt19937_64& random_engine() {
  static std::mt19937_64 engine(7);
  return engine;
}

Eigen::Vector3d random_vector(double scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  auto& r = random_engine();
  return scale * Eigen::Vector3d(normal(r), normal(r), normal(r));
}

Eigen::Quaterniond random_attitude() { return so3_exp(random_vector(1.0)); }

QuadNominal random_quad() {
  QuadNominal x;
  x.position = random_vector(0.5);
  x.velocity = random_vector(1.0);
  x.attitude = random_attitude();
  x.gyro_bias = random_vector(0.05);
  x.accel_bias = random_vector(0.2);
  return x;
}

ImuSample random_imu(double stamp) {
  ImuSample u;
  u.stamp = stamp;
  u.angular_velocity = random_vector(2.0);
  u.linear_acceleration = random_vector(3.0) + Eigen::Vector3d(0, 0, 9.81);
  return u;
}

// Largest |a - b| over a block, relative to the block's largest |b| (absolute when b is 0).
double block_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = b.cwiseAbs().maxCoeff();
  const double error = (a - b).cwiseAbs().maxCoeff();
  return scale > 0 ? error / scale : error;
}

constexpr double kJacobianTolerance = 1e-6;  // per 3x3 block, relative to the block's largest entry
// Five-point central differences, truncation error O(h^4) ~ 1e-12 at this step;
// the rounding error is ~1e-16 |f| / h, so the states start at the origin (the
// Jacobians do not depend on p, being invariant to translation).
constexpr double kStep = 1e-3;

// d f(x [+] d) / d d at d = 0, f returning the difference to the nominal result.
template <int N, class F>
Eigen::MatrixXd five_point(F f) {
  const Eigen::VectorXd first = f(Eigen::Matrix<double, N, 1>::Zero().eval());
  Eigen::MatrixXd jacobian(first.size(), N);
  for (int c = 0; c < N; ++c) {
    const Eigen::Matrix<double, N, 1> d = kStep * Eigen::Matrix<double, N, 1>::Unit(c);
    jacobian.col(c) = (8.0 * (f((1.0 * d).eval()) - f((-1.0 * d).eval())) - (f((2.0 * d).eval()) - f((-2.0 * d).eval()))) /
                      (12.0 * kStep);
  }
  return jacobian;
}

// Compares per 3x3 block; blocks whose numeric entries are all below 1e-12 (zeros of
// the analytic Jacobian) are compared in absolute terms.
double check_blocks(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric, const std::string& what) {
  double worst = 0;
  for (int r = 0; r < analytic.rows(); r += 3)
    for (int c = 0; c < analytic.cols(); c += 3) {
      const Eigen::MatrixXd a = analytic.block(r, c, 3, 3), n = numeric.block(r, c, 3, 3);
      const double scale = n.cwiseAbs().maxCoeff();
      if (scale < 1e-12) {
        EXPECT_LT((a - n).cwiseAbs().maxCoeff(), 1e-12) << what << " block (" << r << ", " << c << ")";
        continue;
      }
      const double e = block_error(a, n);
      worst = std::max(worst, e);
      EXPECT_LT(e, kJacobianTolerance) << what << " block (" << r << ", " << c << ")";
    }
  return worst;
}

}  // namespace

TEST(CableFrame, EqualsTheSimulatorsOnManyDirections) {
  double worst = 0, worst_orthonormality = 0;
  int count = 0;
  auto check = [&](const Eigen::Vector3d& direction) {
    const Eigen::Matrix3d ours = cable_frame(direction), theirs = autotrans::sim::cable_frame(direction);
    worst = std::max(worst, (ours - theirs).cwiseAbs().maxCoeff());
    worst_orthonormality = std::max(worst_orthonormality, (ours.transpose() * ours - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    EXPECT_NEAR(ours.determinant(), 1.0, 1e-12);
    EXPECT_LT((ours.col(2) + direction.normalized()).norm(), 1e-14);
    ++count;
  };
  for (int k = 0; k < 20000; ++k) check(random_vector(1.0 + k % 3));
  // Both sides of the cone |z . e_x| = 0.9 where the reference axis switches.
  for (double margin : {-1e-6, 1e-6, -1e-3, 1e-3})
    for (int k = 0; k < 200; ++k) {
      const double angle = 2 * M_PI * k / 200, axial = 0.9 + margin, radial = std::sqrt(1 - axial * axial);
      for (double sign : {-1.0, 1.0})
        check(Eigen::Vector3d(sign * axial, radial * std::cos(angle), radial * std::sin(angle)));
    }
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) check(sign * Eigen::Vector3d::Unit(axis));
  check(Eigen::Vector3d(0.1, -0.2, -1.0));
  std::printf("cable frame: %d directions, largest difference to sim::cable_frame %.2e, orthonormality %.2e\n", count,
              worst, worst_orthonormality);
  EXPECT_LT(worst, 1e-14);
  EXPECT_LT(worst_orthonormality, 1e-14);
  // Hanging cable: the cable frame is the world frame.
  EXPECT_LT((cable_frame(-Eigen::Vector3d::UnitZ()) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(So3, ExpLogAndRightJacobian) {
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d phi = random_vector(k % 2 ? 1.0 : 1e-7);
    const Eigen::Quaterniond q = so3_exp(phi);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    const Eigen::AngleAxisd reference(phi.norm(), phi.norm() > 0 ? phi.normalized() : Eigen::Vector3d::UnitX());
    EXPECT_LT((q.toRotationMatrix() - reference.toRotationMatrix()).norm(), 1e-14);
    if (phi.norm() < M_PI) {
      EXPECT_LT((so3_log(q) - phi).norm(), 1e-13 * (1 + phi.norm()));
    }
    // Exp(phi + d) = Exp(phi) Exp(J_r d): central differences
    const Eigen::MatrixXd numeric =
        five_point<3>([&](const Eigen::Vector3d& d) -> Eigen::VectorXd { return so3_log(q.conjugate() * so3_exp(phi + d)); });
    EXPECT_LT(block_error(so3_right_jacobian(phi), numeric), kJacobianTolerance);
  }
}

// Constant body rates about a tilted axis and a constant WORLD acceleration: the
// samples are R(t)^T (a + g e_z). Trapezoid and exact attitude integration reproduce
// q(t) = q0 Exp(w t), v = v0 + a t, p = p0 + v0 t + a t^2 / 2 to rounding.
TEST(QuadPropagation, ExactOnConstantAccelerationAndRotation) {
  const double g = 9.81, dt = 0.002, duration = 2.0;
  const Eigen::Vector3d rate(0.4, -0.7, 1.1), acceleration(1.5, -0.8, 2.0);
  QuadNominal x;
  x.position = Eigen::Vector3d(1, 2, 3);
  x.velocity = Eigen::Vector3d(0.5, -0.3, 0.2);
  x.attitude = so3_exp(Eigen::Vector3d(0.2, 0.1, -0.4));
  const QuadNominal start = x;
  auto sample = [&](double t) {
    const Eigen::Quaterniond q = start.attitude * so3_exp(rate * t);
    return ImuSample{t, rate, q.conjugate() * (acceleration + g * Eigen::Vector3d::UnitZ())};
  };
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) x = propagate_quad(x, sample(k * dt), sample((k + 1) * dt), g, nullptr);
  const double t = steps * dt;
  const Eigen::Vector3d p = start.position + start.velocity * t + 0.5 * acceleration * t * t;
  const Eigen::Vector3d v = start.velocity + acceleration * t;
  const double attitude_error = so3_log((start.attitude * so3_exp(rate * t)).conjugate() * x.attitude).norm();
  std::printf("constant acceleration and rotation, 2 s at 500 Hz: |dp| %.2e m, |dv| %.2e m/s, attitude %.2e rad\n",
              (x.position - p).norm(), (x.velocity - v).norm(), attitude_error);
  EXPECT_LT((x.position - p).norm(), 1e-9);
  EXPECT_LT((x.velocity - v).norm(), 1e-9);
  EXPECT_LT(attitude_error, 1e-12);
}

// Uniform circular motion with the nose along the radius (yaw rate W), radius r, and a
// constant climb acceleration: body rates (0, 0, W), specific force (-r W^2, 0, g + a_z).
// The world acceleration rotates, so the trapezoid has a second-order error: per step
// about dt^3 r W^4 / 12 = 3.4e-9 m/s, not accumulating beyond ~1/(W dt) steps.
TEST(QuadPropagation, MatchesUniformCircularMotion) {
  const double g = 9.81, dt = 0.002, r = 1.0, w = 1.5, climb = 0.7, height = 2.0;
  QuadNominal x;
  x.position = Eigen::Vector3d(r, 0, height);
  x.velocity = Eigen::Vector3d(0, r * w, 0);
  const ImuSample u{0.0, Eigen::Vector3d(0, 0, w), Eigen::Vector3d(-r * w * w, 0, g + climb)};
  const int steps = 2000;  // 4 s, more than a full turn
  for (int k = 0; k < steps; ++k) {
    ImuSample u0 = u, u1 = u;
    u0.stamp = k * dt;
    u1.stamp = (k + 1) * dt;
    x = propagate_quad(x, u0, u1, g, nullptr);
  }
  const double t = steps * dt, c = std::cos(w * t), s = std::sin(w * t);
  const Eigen::Vector3d p(r * c, r * s, height + 0.5 * climb * t * t), v(-r * w * s, r * w * c, climb * t);
  const double yaw_error = so3_log(so3_exp(Eigen::Vector3d(0, 0, w * t)).conjugate() * x.attitude).norm();
  std::printf("circle r = %.1f m at %.1f rad/s, 4 s at 500 Hz: |dp| %.2e m, |dv| %.2e m/s, attitude %.2e rad\n", r, w,
              (x.position - p).norm(), (x.velocity - v).norm(), yaw_error);
  EXPECT_LT((x.position - p).norm(), 1e-5);
  EXPECT_LT((x.velocity - v).norm(), 1e-5);
  EXPECT_LT(yaw_error, 1e-12);
}

TEST(QuadPropagation, JacobianMatchesFiniteDifferences) {
  double worst = 0;
  for (double dt : {0.002, 0.02, 0.05}) {
    for (int trial = 0; trial < 20; ++trial) {
      QuadNominal x = random_quad();
      x.position.setZero();
      const ImuSample u0 = random_imu(1.0), u1 = random_imu(1.0 + dt);
      Matrix15d analytic;
      const QuadNominal y = propagate_quad(x, u0, u1, 9.81, &analytic);
      const Eigen::MatrixXd numeric = five_point<15>([&](const Vector15d& d) -> Eigen::VectorXd {
        return boxminus(propagate_quad(boxplus(x, d), u0, u1, 9.81, nullptr), y);
      });
      worst = std::max(worst, check_blocks(analytic, numeric, "dt " + std::to_string(dt)));
    }
  }
  std::printf("quadrotor propagation Jacobian vs five-point differences (step %.0e): worst block relative error %.2e\n",
              kStep, worst);
}

TEST(QuadMocapModel, JacobianMatchesFiniteDifferences) {
  double worst = 0;
  for (double tau : {0.0, 0.001, 0.003, 0.02}) {
    for (int trial = 0; trial < 20; ++trial) {
      QuadNominal x = random_quad();
      x.position.setZero();
      const ImuSample u = random_imu(0.0);
      const QuadMocapModel model = quad_mocap_model(x, u, tau, 9.81);
      // The prediction's difference to the nominal one (position, body-frame rotation).
      const Eigen::MatrixXd numeric = five_point<15>([&](const Vector15d& d) -> Eigen::VectorXd {
        const QuadMocapModel m = quad_mocap_model(boxplus(x, d), u, tau, 9.81);
        Vector6d e;
        e << m.position - model.position, so3_log(model.attitude.conjugate() * m.attitude);
        return e;
      });
      worst = std::max(worst, check_blocks(model.jacobian, numeric, "tau " + std::to_string(tau)));
      // The residual of the model's own prediction is zero.
      EXPECT_LT(quad_mocap_residual(model, model.position, model.attitude).norm(), 1e-15);
    }
  }
  std::printf("quadrotor motion capture Jacobian: worst block relative error %.2e\n", worst);
}

namespace {

// A swinging cable (up to 40 deg from the vertical, far from the switching cone of
// cable_frame.hpp) from a random quadrotor pose and mount.
struct PayloadCase {
  PayloadNominal x;
  QuadPose quad0, quad1;
  Eigen::Vector3d f0, f1;
};

PayloadCase random_payload_case(double dt) {
  PayloadCase c;
  c.quad0.position = random_vector(0.5);
  c.quad0.rotation = random_attitude().toRotationMatrix();
  c.quad1.position = c.quad0.position + dt * random_vector(2.0);
  c.quad1.rotation = c.quad0.rotation * so3_exp(dt * random_vector(3.0)).toRotationMatrix();
  c.x.mount = random_vector(0.03);
  std::uniform_real_distribution<double> uniform(-0.6, 0.6);
  const Eigen::Vector3d down(uniform(random_engine()), uniform(random_engine()), -1.0);
  c.x.position = c.quad0.position + c.quad0.rotation * c.x.mount + 0.668 * down.normalized();
  c.x.velocity = random_vector(1.0);
  c.x.accel_bias = random_vector(0.2);
  c.f0 = Eigen::Vector3d(0, 0, 9.81) + random_vector(2.0);
  c.f1 = c.f0 + random_vector(0.5);
  return c;
}

PayloadNominal perturbed(const PayloadNominal& x, const Vector12d& d) {
  PayloadNominal s = x;
  s.position += d.segment<3>(kPayloadPos);
  s.velocity += d.segment<3>(kPayloadVel);
  s.accel_bias += d.segment<3>(kCableBias);
  s.mount += d.segment<3>(kCableMount);
  return s;
}

}  // namespace

TEST(CableFrame, JacobianMatchesFiniteDifferences) {
  double worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Any direction but within 1e-2 of the switching cone (the frame jumps there).
    Eigen::Vector3d d = random_vector(1.0);
    if (std::abs(std::abs(d.normalized().x()) - kCableFrameSwitch) < 1e-2) continue;
    const Eigen::Vector3d v = random_vector(5.0);
    const Eigen::Matrix3d analytic = cable_frame_jacobian(d, v);
    const Eigen::MatrixXd numeric = five_point<3>(
        [&](const Eigen::Vector3d& e) -> Eigen::VectorXd { return cable_frame(d + e) * v - cable_frame(d) * v; });
    const double e = block_error(analytic, numeric);
    worst = std::max(worst, e);
    EXPECT_LT(e, kJacobianTolerance) << "trial " << trial;
  }
  std::printf("cable frame Jacobian d(C v)/d d vs five-point differences: worst relative error %.2e\n", worst);
}

TEST(PayloadModels, JacobiansMatchFiniteDifferences) {
  double worst = 0, worst_mount = 0;
  for (double dt : {0.004, 0.02, 0.05}) {
    for (int trial = 0; trial < 20; ++trial) {
      const PayloadCase c = random_payload_case(dt);
      const double tau = 0.003;
      Matrix12d analytic;
      const PayloadNominal y = propagate_payload(c.x, c.quad0, c.f0, c.quad1, c.f1, dt, 9.81, &analytic);
      const PayloadMocapModel model = payload_mocap_model(c.x, c.quad0, c.f0, tau, 9.81);
      const CableLengthModel length = cable_length_model(c.x, c.quad0);
      const Eigen::MatrixXd numeric = five_point<12>([&](const Vector12d& d) -> Eigen::VectorXd {
        const PayloadNominal s = propagate_payload(perturbed(c.x, d), c.quad0, c.f0, c.quad1, c.f1, dt, 9.81, nullptr);
        Vector12d e;
        e << s.position - y.position, s.velocity - y.velocity, s.accel_bias - y.accel_bias, s.mount - y.mount;
        return e;
      });
      const Eigen::MatrixXd numeric_h = five_point<12>([&](const Vector12d& d) -> Eigen::VectorXd {
        return payload_mocap_model(perturbed(c.x, d), c.quad0, c.f0, tau, 9.81).position - model.position;
      });
      const std::string what = "dt " + std::to_string(dt);
      worst = std::max(worst, check_blocks(analytic, numeric, "propagation, " + what));
      worst = std::max(worst, check_blocks(model.jacobian, numeric_h, "motion capture, " + what));
      worst_mount = std::max(worst_mount, block_error(analytic.block<6, 3>(0, kCableMount), numeric.block(0, kCableMount, 6, 3)));
      // The length: a 1 x 12 row, compared per 1 x 3 block.
      const Eigen::MatrixXd numeric_l = five_point<12>([&](const Vector12d& d) -> Eigen::VectorXd {
        return Eigen::VectorXd::Constant(1, cable_length_model(perturbed(c.x, d), c.quad0).length - length.length);
      });
      for (int b = 0; b < 12; b += 3) {
        const Eigen::MatrixXd a = length.jacobian.block<1, 3>(0, b), n = numeric_l.block(0, b, 1, 3);
        const double e = n.cwiseAbs().maxCoeff() < 1e-12 ? (a - n).cwiseAbs().maxCoeff() : block_error(a, n);
        worst = std::max(worst, e);
        EXPECT_LT(e, kJacobianTolerance) << "cable length, block " << b;
      }
      // The frame of the model is the frame of the estimated (not the nominal) mount.
      EXPECT_LT((payload_cable_frame(c.x, c.quad0).col(2) +
                 cable_vector(c.x.position, c.quad0, c.x.mount).normalized()).norm(), 1e-14);
    }
  }
  std::printf("payload propagation, motion capture and cable length Jacobians (12 states): worst block relative "
              "error %.2e (mount columns of F: %.2e)\n", worst, worst_mount);
}

// With the bias, mount and pose of a hanging payload at rest, propagation keeps it at
// rest: the estimated mount's frame turns the cable accelerometer's g back to world z.
TEST(PayloadModels, RestUnderAnOffsetMountNeedsTheTrueMount) {
  QuadPose quad;
  quad.position = Eigen::Vector3d(0, 0, 2.168);
  const Eigen::Vector3d true_mount(0.05, 0, 0);
  PayloadNominal x;
  x.position = quad.position + true_mount - 0.668 * Eigen::Vector3d::UnitZ();
  x.mount = true_mount;
  const Eigen::Vector3d f(0, 0, 9.81);  // the true cable is vertical: its frame is the world's
  const PayloadNominal y = propagate_payload(x, quad, f, quad, f, 0.004, 9.81, nullptr);
  EXPECT_LT((y.velocity - x.velocity).norm(), 1e-15);
  // The nominal mount (centre of mass) tilts the frame by atan(0.05 / 0.668) = 4.28 deg:
  // 9.81 sin(4.28 deg) = 0.73 m/s^2 of horizontal acceleration.
  PayloadNominal nominal = x;
  nominal.mount.setZero();
  const PayloadNominal z = propagate_payload(nominal, quad, f, quad, f, 0.004, 9.81, nullptr);
  const Eigen::Vector3d acceleration = (z.velocity - x.velocity) / 0.004;
  std::printf("hanging payload, mount 5 cm forward: with the nominal mount's frame the acceleration is "
              "(%.3f, %.3f, %.3f) m/s^2\n", acceleration.x(), acceleration.y(), acceleration.z());
  EXPECT_NEAR(std::hypot(acceleration.x(), acceleration.y()), 9.81 * std::sin(std::atan(0.05 / 0.668)), 1e-3);
}

TEST(ProcessNoise, IsTheExactWhiteAccelerationDiscretisation) {
  const ImuNoiseDensities n;
  const double dt = 0.002;
  Matrix15d q = Matrix15d::Zero();
  add_quad_process_noise(q, dt, n);
  const double s2 = n.accel_noise_density * n.accel_noise_density;
  EXPECT_DOUBLE_EQ(q(kPos, kPos), s2 * dt * dt * dt / 3);
  EXPECT_DOUBLE_EQ(q(kPos, kVel), s2 * dt * dt / 2);
  EXPECT_DOUBLE_EQ(q(kVel, kVel), s2 * dt);
  EXPECT_DOUBLE_EQ(q(kAtt + 1, kAtt + 1), n.gyro_noise_density * n.gyro_noise_density * dt);
  EXPECT_DOUBLE_EQ(q(kAccelBias + 2, kAccelBias + 2), n.accel_bias_walk * n.accel_bias_walk * dt);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix15d>(q).eigenvalues().minCoeff(), 0.0);
}
