// Closed-loop facts of the RTI NMPC with its own model as the plant (RK4 at 1 ms,
// controller at 100 Hz): hover recovery, circle tracking, external-force compensation,
// bounds, and convergence of iterated RTI on a fixed problem.
#include "autotrans/nmpc/nmpc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "closed_loop.hpp"
#include "test_states.hpp"

using namespace autotrans::nmpc;
using autotrans::nmpc::test::ClosedLoop;
using autotrans::nmpc::test::hover_reference;

namespace {

const Eigen::Vector3d kHoverPayload(0, 0, 1);

void expect_valid_input(const Input& u, const NmpcParams& p, double t) {
  ASSERT_TRUE(u.allFinite()) << "t = " << t;
  EXPECT_GE(u(0), p.thrust_min - 1e-6) << "t = " << t;
  EXPECT_LE(u(0), p.thrust_max + 1e-6) << "t = " << t;
  EXPECT_LE(u.tail<3>().cwiseAbs().maxCoeff(), p.rate_max + 1e-6) << "t = " << t;
}

double payload_error(const State& x, const Eigen::Vector3d& target) {
  return (x.segment<3>(index::kPayloadPosition) - target).norm();
}

// Payload on a horizontal circle (centre c, radius r, angular rate w), yaw 0, and the full
// consistent state/input from the taut-cable flatness relations, derivatives of rho and of
// the attitude by central differences:
//   rho = -(a_L + g e_z)/|a_L + g e_z|, x_Q = x_L - l rho, T = m_L |a_L + g e_z|,
//   f R e_z = m_Q (a_Q + g e_z) - T rho, a_Q = a_L - l rho_ddot, omega = 2 vec(q^* q_dot).
struct Circle {
  ModelParams params;
  Eigen::Vector3d centre{0, 0, 1};
  double radius = 1.0, rate = 0.5;

  Eigen::Vector3d payload(double t, int derivative) const {
    const double c = std::cos(rate * t), s = std::sin(rate * t), w = std::pow(rate, derivative);
    switch (derivative % 4) {
      case 0: return (derivative == 0 ? centre : Eigen::Vector3d::Zero()) + radius * w * Eigen::Vector3d(c, s, 0);
      case 1: return radius * w * Eigen::Vector3d(-s, c, 0);
      case 2: return radius * w * Eigen::Vector3d(-c, -s, 0);
      default: return radius * w * Eigen::Vector3d(s, -c, 0);
    }
  }
  Eigen::Vector3d cable(double t) const {
    return -(payload(t, 2) + params.gravity * Eigen::Vector3d::UnitZ()).normalized();
  }
  Eigen::Vector3d thrust_vector(double t) const {
    constexpr double h = 1e-3;
    const Eigen::Vector3d rho_ddot = (cable(t + h) - 2 * cable(t) + cable(t - h)) / (h * h);
    const Eigen::Vector3d a_q = payload(t, 2) - params.cable_length * rho_ddot;
    const double tension = params.payload_mass * (payload(t, 2) + params.gravity * Eigen::Vector3d::UnitZ()).norm();
    return params.quad_mass * (a_q + params.gravity * Eigen::Vector3d::UnitZ()) - tension * cable(t);
  }
  Eigen::Quaterniond attitude(double t) const {
    const Eigen::Vector3d z = thrust_vector(t).normalized();
    const Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitX()).normalized();
    Eigen::Matrix3d r;
    r << y.cross(z), y, z;
    return Eigen::Quaterniond(r);
  }
  ReferencePoint point(double t) const {
    using namespace index;
    constexpr double h = 1e-4;
    ReferencePoint p;
    const Eigen::Vector3d rho = cable(t), rho_dot = (cable(t + h) - cable(t - h)) / (2 * h);
    p.state.segment<3>(kPayloadPosition) = payload(t, 0);
    p.state.segment<3>(kPayloadVelocity) = payload(t, 1);
    p.state.segment<3>(kQuadPosition) = payload(t, 0) - params.cable_length * rho;
    p.state.segment<3>(kQuadVelocity) = payload(t, 1) - params.cable_length * rho_dot;
    p.state.segment<3>(kCableDirection) = rho;
    p.state.segment<3>(kCableRate) = rho_dot;
    const Eigen::Quaterniond q = attitude(t);
    p.state.segment<4>(kAttitude) = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    const Eigen::Quaterniond q_dot(Eigen::Vector4d((attitude(t + h).coeffs() - attitude(t - h).coeffs()) / (2 * h)));
    p.input(kThrust) = thrust_vector(t).norm();
    p.input.tail<3>() = 2 * (q.conjugate() * q_dot).vec();
    return p;
  }
};

}  // namespace

TEST(NmpcParams, ValidateNamesTheBadField) {
  NmpcParams p;
  EXPECT_NO_THROW(p.validate());
  p.thrust_max = 0.1;
  test::expect_rejected_naming(p, "thrust_max");
  p = NmpcParams{};
  p.input_weight(2) = 0;
  EXPECT_THROW(Nmpc{p}, std::invalid_argument);
}

TEST(Nmpc, OffsetHoverConvergesWithinOneCentimetreInThreeSeconds) {
  const NmpcParams params;
  const PayloadModel model(params.model);
  const State start = model.hover_state(kHoverPayload + Eigen::Vector3d(0.5, -0.3, 0.2), 0.3);
  ClosedLoop loop(params, start, hover_reference(model, kHoverPayload));
  const State target = model.hover_state(kHoverPayload, 0);
  double worst_after = 0;
  while (loop.time() < 5.0 - 1e-9) {
    expect_valid_input(loop.step(), params, loop.time());
    if (loop.time() >= 3.0) {
      worst_after = std::max({worst_after, payload_error(loop.state(), kHoverPayload),
                              (loop.state().segment<3>(index::kQuadPosition) - target.segment<3>(index::kQuadPosition)).norm()});
    }
  }
  std::printf("hover: worst position error after 3 s %.2e m\n", worst_after);
  EXPECT_LT(worst_after, 0.01);
  EXPECT_LT(loop.controller().last_qp_result().residual, 1e-6);
}

// Issue 19: the AutoTrans NMPC stopped with an infeasible QP when the measured velocity
// left a hard bound. This one bounds only its inputs (thrust, body rates), so every state
// has a feasible QP: from 8 m/s sideways and 3 m/s down (2.8 times the planner's speed
// limit) with the cable swung 40 degrees, every cycle returns bounded finite inputs and
// the vehicle comes back to the hover point.
TEST(Nmpc, AStateFarOutsideTheFlightEnvelopeStillGetsBoundedInputsAndRecovers) {
  const NmpcParams params;
  const PayloadModel model(params.model);
  State start = model.hover_state(kHoverPayload, 0.0);
  const Eigen::Vector3d velocity(8.0, 0.0, -3.0);
  start.segment<3>(index::kPayloadVelocity) = velocity;
  start.segment<3>(index::kQuadVelocity) = velocity;
  const double swing = 40.0 * M_PI / 180.0;
  const Eigen::Vector3d rho(std::sin(swing), 0.0, -std::cos(swing));  // quadrotor to payload
  start.segment<3>(index::kCableDirection) = rho;
  start.segment<3>(index::kQuadPosition) =
      start.segment<3>(index::kPayloadPosition) - params.model.cable_length * rho;
  ClosedLoop loop(params, start, hover_reference(model, kHoverPayload));
  double worst_residual = 0, final_error = 0;
  while (loop.time() < 10.0 - 1e-9) {
    expect_valid_input(loop.step(), params, loop.time());
    worst_residual = std::max(worst_residual, loop.controller().last_qp_result().residual);
    final_error = payload_error(loop.state(), kHoverPayload);
  }
  std::printf("far state: worst QP residual %.2e, payload error after 10 s %.3f m\n", worst_residual, final_error);
  EXPECT_LT(worst_residual, 1e-5);  // every QP solved (qp.tolerance 1e-6)
  EXPECT_LT(final_error, 0.05);
}

TEST(Nmpc, TracksASlowCircle) {
  // 1 m radius at 0.5 rad/s (0.5 m/s), starting on the reference.
  const NmpcParams params;
  Circle circle;
  circle.params = params.model;
  const auto reference = [&](double t, std::vector<ReferencePoint>& out) {
    for (size_t k = 0; k < out.size(); ++k) out[k] = circle.point(t + params.step * static_cast<double>(k));
  };
  ClosedLoop loop(params, circle.point(0).state, reference);
  double worst = 0, sum_sq = 0;
  int samples = 0;
  while (loop.time() < 8.0 - 1e-9) {
    expect_valid_input(loop.step(), params, loop.time());
    const double e = payload_error(loop.state(), circle.payload(loop.time(), 0));
    worst = std::max(worst, e);
    sum_sq += e * e;
    ++samples;
  }
  const double rms = std::sqrt(sum_sq / samples);
  std::printf("circle: payload error max %.2e m, rms %.2e m\n", worst, rms);
  // Plant = model and a consistent reference: only the RTI's one-iteration lag remains.
  EXPECT_LT(worst, 0.002);
  EXPECT_LT(rms, 0.001);
}

TEST(Nmpc, KnownExternalForceRemovesTheSteadyStateError) {
  NmpcParams params;
  const PayloadModel model(params.model);
  ExternalForces forces;
  forces.on_quad = Eigen::Vector3d(1.0, -0.5, 0.3);
  forces.on_payload = Eigen::Vector3d(0.0, 0.3, -0.2);
  auto final_error = [&](bool compensate) {
    ClosedLoop loop(params, model.hover_state(kHoverPayload, 0), hover_reference(model, kHoverPayload));
    loop.set_plant_forces(forces);
    if (compensate) loop.controller().set_external_forces(forces);
    while (loop.time() < 6.0 - 1e-9) expect_valid_input(loop.step(), params, loop.time());
    return payload_error(loop.state(), kHoverPayload);
  };
  const double without = final_error(false), with = final_error(true);
  // What remains with the parameter comes from the hover reference, whose level attitude
  // and nominal thrust are not the equilibrium under these forces.
  std::printf("constant force: final payload error %.2e m without, %.2e m with the parameter\n", without, with);
  EXPECT_GT(without, 0.02);
  EXPECT_LT(with, 0.2 * without);
  EXPECT_LT(with, 0.01);
}

TEST(Nmpc, IteratedRtiConvergesToAFeasibleOptimum) {
  // Same state and reference every iteration: RTI becomes Gauss-Newton SQP on one OCP.
  NmpcParams params;
  params.qp.tolerance = 1e-10;
  const PayloadModel model(params.model);
  Nmpc nmpc(params);
  const std::vector<ReferencePoint> reference(static_cast<size_t>(params.horizon + 1),
                                              ReferencePoint{model.hover_state(kHoverPayload, 0), model.hover_input()});
  nmpc.set_reference(reference);
  const State start = model.hover_state(kHoverPayload + Eigen::Vector3d(0.3, 0.2, -0.1), 0.2);
  nmpc.initialize(start);
  for (int i = 0; i < 15; ++i) {
    nmpc.prepare();
    nmpc.feedback(start);
  }
  EXPECT_LT(nmpc.last_step_norm(), 1e-8);
  // Converged nodes satisfy the discrete dynamics.
  double defect = 0;
  for (int k = 0; k < params.horizon; ++k) {
    const State next = model.rk4_step(nmpc.predicted_states()[k], nmpc.predicted_inputs()[k], ExternalForces{}, params.step);
    defect = std::max(defect, state_difference(next, nmpc.predicted_states()[k + 1]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(defect, 1e-8);
  for (const Input& u : nmpc.predicted_inputs()) expect_valid_input(u, params, 0);
}

TEST(Nmpc, QuaternionSignOfStateAndReferenceDoesNotMatter) {
  // q and -q are the same attitude: flipping the sign of the reference's and of the measured
  // quaternion must give the same control.
  const NmpcParams params;
  const PayloadModel model(params.model);
  const State start = model.hover_state(kHoverPayload + Eigen::Vector3d(0.2, -0.1, 0.1), 2.0);
  auto first_input = [&](bool flip_reference, bool flip_state) {
    Nmpc nmpc(params);
    ReferencePoint point{model.hover_state(kHoverPayload, 0.5), model.hover_input()};
    if (flip_reference) point.state.segment<4>(index::kAttitude) *= -1;
    nmpc.set_reference(std::vector<ReferencePoint>(static_cast<size_t>(params.horizon + 1), point));
    nmpc.initialize(start);
    nmpc.prepare();
    State measured = start;
    if (flip_state) measured.segment<4>(index::kAttitude) *= -1;
    return nmpc.feedback(measured);
  };
  const Input plain = first_input(false, false);
  EXPECT_LT((first_input(true, false) - plain).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((first_input(false, true) - plain).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(plain.tail<3>().norm(), 0.1);  // a real correction (yaw 2.0 vs 0.5, position offset)
}
