// Facts of the NMPC prediction model: analytic Jacobians and RK4 sensitivities against
// finite differences, hover equilibrium, the cable constraint, quaternion kinematics,
// error-state calculus.
#include "autotrans/nmpc/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test_states.hpp"

using namespace autotrans::nmpc;
using autotrans::nmpc::test::some_forces;
using autotrans::nmpc::test::some_input;
using autotrans::nmpc::test::swinging_state;

namespace {

// max |a - b| / max(1, max |b|)
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Central differences of g: R^n -> R^m at z.
template <class Function>
Eigen::MatrixXd numeric_jacobian(const Function& g, const Eigen::VectorXd& z, double step) {
  const Eigen::VectorXd g0 = g(z);
  Eigen::MatrixXd j(g0.size(), z.size());
  for (int i = 0; i < z.size(); ++i) {
    Eigen::VectorXd plus = z, minus = z;
    plus(i) += step;
    minus(i) -= step;
    j.col(i) = (g(plus) - g(minus)) / (2 * step);
  }
  return j;
}

}  // namespace

TEST(ModelParams, ValidateNamesTheBadField) {
  ModelParams p;
  EXPECT_NO_THROW(p.validate());
  p.cable_length = 0;
  test::expect_rejected_naming(p, "cable_length");
  p = ModelParams{};
  p.payload_mass = std::nan("");
  EXPECT_THROW(PayloadModel{p}, std::invalid_argument);
}

TEST(PayloadModel, HoverIsAnEquilibriumWithTensionMLg) {
  const PayloadModel model(ModelParams{});
  const State x = model.hover_state({1, 2, 3}, 0.7);
  const Accelerations acc = model.accelerations(x, model.hover_input(), ExternalForces{});
  EXPECT_NEAR(acc.tension, 0.283 * 9.81, 1e-12);
  EXPECT_LT(model.derivative(x, model.hover_input(), ExternalForces{}).norm(), 1e-12);
}

TEST(PayloadModel, ConstantForcesShiftTheEquilibrium) {
  // A 0.5 N downward pull on the payload, balanced by 0.5 N more thrust: still at rest,
  // and the cable carries the extra 0.5 N.
  const ModelParams params;
  const PayloadModel model(params);
  ExternalForces forces;
  forces.on_payload = Eigen::Vector3d(0, 0, -0.5);  // extra weight on the payload
  State x = model.hover_state({0, 0, 0}, 0);
  Input u = model.hover_input();
  u(0) += 0.5;
  const Accelerations acc = model.accelerations(x, u, forces);
  EXPECT_NEAR(acc.tension, params.payload_mass * params.gravity + 0.5, 1e-12);
  EXPECT_LT(acc.quad.norm() + acc.payload.norm() + acc.cable.norm(), 1e-12);
}

TEST(PayloadModel, CableKinematicsHoldIdentically) {
  // a_L - a_Q = l rho_ddot and rho . rho_ddot = -|rho_dot|^2 at an arbitrary state.
  const ModelParams params;
  const PayloadModel model(params);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const State x = swinging_state(params, seed);
    const Accelerations acc = model.accelerations(x, some_input(), some_forces());
    EXPECT_LT((acc.payload - acc.quad - params.cable_length * acc.cable).norm(), 1e-12);
    const Eigen::Vector3d rho = x.segment<3>(index::kCableDirection), rho_dot = x.segment<3>(index::kCableRate);
    EXPECT_NEAR(rho.dot(acc.cable), -rho_dot.squaredNorm(), 1e-12);
    // Momentum balance of the whole system: m_Q a_Q + m_L a_L = f R e_z + f_Q + f_L - (m_Q + m_L) g e_z.
    const Eigen::Quaterniond q(x(18), x(19), x(20), x(21));
    const Eigen::Vector3d total = params.quad_mass * acc.quad + params.payload_mass * acc.payload;
    const Eigen::Vector3d expected = some_input()(0) * (q * Eigen::Vector3d::UnitZ()) + some_forces().on_quad +
                                     some_forces().on_payload -
                                     (params.quad_mass + params.payload_mass) * params.gravity * Eigen::Vector3d::UnitZ();
    EXPECT_LT((total - expected).norm(), 1e-12);
  }
}

TEST(PayloadModel, JacobiansMatchFiniteDifferences) {
  const ModelParams params;
  const PayloadModel model(params);
  const ExternalForces forces = some_forces();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const State x = swinging_state(params, seed);
    const Input u = some_input();
    StateJacobian a;
    InputJacobian b;
    model.linearize(x, u, forces, nullptr, &a, &b);
    const auto f_of_x = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return model.derivative(State(z), u, forces);
    };
    const auto f_of_u = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return model.derivative(x, Input(z), forces);
    };
    EXPECT_LT(relative_error(a, numeric_jacobian(f_of_x, x, 1e-6)), 1e-6) << "seed " << seed;
    EXPECT_LT(relative_error(b, numeric_jacobian(f_of_u, u, 1e-6)), 1e-6) << "seed " << seed;
  }
}

TEST(PayloadModel, Rk4SensitivitiesMatchFiniteDifferencesOfTheDiscreteMap) {
  const ModelParams params;
  const PayloadModel model(params);
  const ExternalForces forces = some_forces();
  constexpr double kDt = 0.04;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const State x = swinging_state(params, seed);
    const Input u = some_input();
    State next;
    StateJacobian a;
    InputJacobian b;
    model.rk4_step_with_sensitivities(x, u, forces, kDt, &next, &a, &b);
    EXPECT_LT((next - model.rk4_step(x, u, forces, kDt)).norm(), 1e-14);
    const auto step_x = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return model.rk4_step(State(z), u, forces, kDt);
    };
    const auto step_u = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      return model.rk4_step(x, Input(z), forces, kDt);
    };
    EXPECT_LT(relative_error(a, numeric_jacobian(step_x, x, 1e-6)), 1e-6) << "seed " << seed;
    EXPECT_LT(relative_error(b, numeric_jacobian(step_u, u, 1e-6)), 1e-6) << "seed " << seed;
  }
}

TEST(PayloadModel, Rk4KeepsTheCableConstraintAndLength) {
  // x_L - x_Q - l rho is linear in the state and its second derivative vanishes, so
  // RK4 keeps it exactly; |rho| drifts only by the integration error.
  const ModelParams params;
  const PayloadModel model(params);
  State x = swinging_state(params, 7);
  for (int k = 0; k < 1000; ++k) x = model.rk4_step(x, some_input(), some_forces(), 0.001);
  using namespace index;
  const Eigen::Vector3d gap =
      x.segment<3>(kPayloadPosition) - x.segment<3>(kQuadPosition) - params.cable_length * x.segment<3>(kCableDirection);
  EXPECT_LT(gap.norm(), 1e-12);
  EXPECT_NEAR(x.segment<3>(kCableDirection).norm(), 1.0, 1e-9);
  EXPECT_NEAR(x.segment<3>(kCableDirection).dot(x.segment<3>(kCableRate)), 0.0, 1e-9);
}

TEST(PayloadModel, QuaternionFollowsConstantBodyRatesExactly) {
  // q(t) = q0 (x) (cos(|w| t/2), sin(|w| t/2) w/|w|) for constant body rates w.
  const PayloadModel model(ModelParams{});
  State x = model.hover_state({0, 0, 0}, 0.4);
  Input u = model.hover_input();
  u.tail<3>() = Eigen::Vector3d(0.9, -0.4, 1.3);
  const double t = 1.0;
  for (int k = 0; k < 1000; ++k) x = model.rk4_step(x, u, ExternalForces{}, t / 1000);
  const Eigen::Vector3d w = u.tail<3>();
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(std::cos(0.2), 0, 0, std::sin(0.2)) * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
  const Eigen::Vector4d q = x.segment<4>(index::kAttitude);
  EXPECT_LT((q - Eigen::Vector4d(expected.w(), expected.x(), expected.y(), expected.z())).norm(), 1e-10);
}

TEST(ErrorState, RetractionInvertsDifferenceAndIgnoresQuaternionSign) {
  const ModelParams params;
  const State a = swinging_state(params, 3), b = swinging_state(params, 4);
  const ErrorState d = state_difference(a, b);
  const State back = state_retract(b, d);
  EXPECT_LT((back - a).norm(), 1e-12);
  State a_flipped = a;
  a_flipped.segment<4>(index::kAttitude) *= -1;
  EXPECT_LT((state_difference(a_flipped, b) - d).norm(), 1e-12);
  EXPECT_LT(state_difference(a, a).norm(), 1e-15);
}

TEST(ErrorState, AttitudeJacobiansMatchFiniteDifferences) {
  const ModelParams params;
  const State a = swinging_state(params, 5), b = swinging_state(params, 6);
  const auto retract = [&](const Eigen::VectorXd& theta) -> Eigen::VectorXd {
    ErrorState d = ErrorState::Zero();
    d.segment<3>(index::kAttitude) = theta;
    return state_retract(b, d).segment<4>(index::kAttitude);
  };
  EXPECT_LT(relative_error(attitude_retract_jacobian(b.segment<4>(index::kAttitude)),
                           numeric_jacobian(retract, Eigen::Vector3d::Zero(), 1e-6)),
            1e-8);
  const auto difference = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    State x = a;
    x.segment<4>(index::kAttitude) = q;
    return state_difference(x, b).segment<3>(index::kAttitude);
  };
  EXPECT_LT(relative_error(attitude_difference_jacobian(a.segment<4>(index::kAttitude), b.segment<4>(index::kAttitude)),
                           numeric_jacobian(difference, a.segment<4>(index::kAttitude), 1e-6)),
            1e-8);
}
