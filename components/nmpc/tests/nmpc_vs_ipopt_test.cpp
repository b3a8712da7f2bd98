// Offline check: the OCP of nmpc.hpp solved to convergence by Ipopt (full-space multiple
// shooting NLP in the 22-dim state, Lagrangian Hessian from the exact quadratic cost and
// central differences of the analytic dynamics Jacobians) against iterated RTI (Gauss-Newton
// SQP in the 21-dim error state, Riccati IPM). A Gauss-Newton fixed point is a KKT point of
// the same NLP, so both must give the same inputs, states and cost.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "autotrans/nmpc/nmpc.hpp"

using namespace autotrans::nmpc;

namespace {

// Variables z = [x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N];
// constraints x_0 - x_init = 0 and x_{k+1} - F(x_k, u_k) = 0.
class OcpNlp : public Ipopt::TNLP {
 public:
  OcpNlp(const NmpcParams& params, const std::vector<ReferencePoint>& reference, const ExternalForces& forces,
         const State& initial)
      : params_(params), model_(params.model), reference_(reference), forces_(forces), initial_(initial) {}

  std::vector<State> states;
  std::vector<Input> inputs;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = kStage * horizon() + kStateSize;
    m = kStateSize * (horizon() + 1);
    nnz_jac_g = kStateSize + horizon() * (kStateSize * kStage + kStateSize);
    nnz_h_lag = horizon() * kStage * (kStage + 1) / 2 + kStateSize * (kStateSize + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (int i = 0; i < n; ++i) {
      x_l[i] = -1e20;
      x_u[i] = 1e20;
    }
    for (int k = 0; k < horizon(); ++k) {
      const int u = kStage * k + kStateSize;
      x_l[u] = params_.thrust_min;
      x_u[u] = params_.thrust_max;
      for (int i = 1; i < kInputSize; ++i) {
        x_l[u + i] = -params_.rate_max;
        x_u[u + i] = params_.rate_max;
      }
    }
    for (int i = 0; i < m; ++i) g_l[i] = g_u[i] = 0;
    return true;
  }

  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* z, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    // The reference itself (inputs clamped), node 0 at the initial state.
    for (int k = 0; k <= horizon(); ++k) {
      Eigen::Map<State>(z + kStage * k) = k == 0 ? initial_ : reference_[k].state;
      if (k < horizon()) {
        Input u = reference_[k].input;
        u(0) = std::clamp(u(0), params_.thrust_min + 0.1, params_.thrust_max - 0.1);
        Eigen::Map<Input>(z + kStage * k + kStateSize) = u;
      }
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number& value) override {
    value = 0;
    for (int k = 0; k <= horizon(); ++k) {
      const ErrorState r = state_difference(node(z, k), reference_[k].state);
      value += 0.5 * state_scale(k) * r.dot(params_.state_weight.cwiseProduct(r));
      if (k < horizon()) {
        const Input e = input(z, k) - reference_[k].input;
        value += 0.5 * input_scale(k) * e.dot(params_.input_weight.cwiseProduct(e));
      }
    }
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Number* grad) override {
    for (int i = 0; i < n; ++i) grad[i] = 0;
    for (int k = 0; k <= horizon(); ++k) {
      const State x = node(z, k);
      const ErrorState weighted =
          state_scale(k) * params_.state_weight.cwiseProduct(state_difference(x, reference_[k].state));
      Eigen::Map<State> g(grad + kStage * k);
      g.head<index::kAttitude>() = weighted.head<index::kAttitude>();
      g.tail<4>() = attitude_difference_jacobian(x.tail<4>(), reference_[k].state.tail<4>()).transpose() *
                    weighted.tail<3>();
      if (k < horizon())
        Eigen::Map<Input>(grad + kStage * k + kStateSize) =
            input_scale(k) * params_.input_weight.cwiseProduct(input(z, k) - reference_[k].input);
    }
    return true;
  }


  bool eval_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Number* g) override {
    Eigen::Map<State> initial_defect(g);
    initial_defect = node(z, 0) - initial_;
    for (int k = 0; k < horizon(); ++k) {
      State next;
      discrete_step(node(z, k), input(z, k), &next, nullptr, nullptr);
      Eigen::Map<State>(g + kStateSize * (k + 1)) = node(z, k + 1) - next;
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    int e = 0;
    if (values == nullptr) {
      for (int i = 0; i < kStateSize; ++i, ++e) rows[e] = i, cols[e] = i;
      for (int k = 0; k < horizon(); ++k) {
        const int row = kStateSize * (k + 1);
        for (int i = 0; i < kStateSize; ++i)
          for (int j = 0; j < kStage; ++j, ++e) rows[e] = row + i, cols[e] = kStage * k + j;
        for (int i = 0; i < kStateSize; ++i, ++e) rows[e] = row + i, cols[e] = kStage * (k + 1) + i;
      }
      return true;
    }
    for (int i = 0; i < kStateSize; ++i) values[e++] = 1;
    StateJacobian a;
    InputJacobian b;
    for (int k = 0; k < horizon(); ++k) {
      discrete_step(node(z, k), input(z, k), nullptr, &a, &b);
      for (int i = 0; i < kStateSize; ++i) {
        for (int j = 0; j < kStateSize; ++j) values[e++] = -a(i, j);
        for (int j = 0; j < kInputSize; ++j) values[e++] = -b(i, j);
      }
      for (int i = 0; i < kStateSize; ++i) values[e++] = 1;
    }
    return true;
  }

  // Hessian of the Lagrangian, block diagonal over the stages. The cost is exactly quadratic
  // (the attitude error 2 s vec(q_r^* q) is linear in q): J' W J. The dynamics' curvature
  // -sum_i lambda_i d^2 F_i is the central difference of the analytic [A B]' lambda.
  bool eval_h(Ipopt::Index, const Ipopt::Number* z, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    int e = 0;
    if (values == nullptr) {
      for (int k = 0; k <= horizon(); ++k) {
        const int size = k < horizon() ? kStage : kStateSize;
        for (int i = 0; i < size; ++i)
          for (int j = 0; j <= i; ++j, ++e) rows[e] = kStage * k + i, cols[e] = kStage * k + j;
      }
      return true;
    }
    using Block = Eigen::Matrix<double, kStage, kStage>;
    using StageVector = Eigen::Matrix<double, kStage, 1>;
    for (int k = 0; k <= horizon(); ++k) {
      Block h = Block::Zero();
      const State x = node(z, k);
      Eigen::Matrix<double, kErrorSize, kStateSize> j = Eigen::Matrix<double, kErrorSize, kStateSize>::Zero();
      j.topLeftCorner<index::kAttitude, index::kAttitude>().setIdentity();
      j.bottomRightCorner<3, 4>() = attitude_difference_jacobian(x.tail<4>(), reference_[k].state.tail<4>());
      const ErrorState w = state_scale(k) * params_.state_weight;
      h.topLeftCorner<kStateSize, kStateSize>() = obj_factor * j.transpose() * w.asDiagonal() * j;
      if (k < horizon()) {
        h.bottomRightCorner<kInputSize, kInputSize>() =
            obj_factor * (input_scale(k) * params_.input_weight).asDiagonal().toDenseMatrix();
        const Eigen::Map<const State> multiplier(lambda + kStateSize * (k + 1));
        auto adjoint = [&](const StageVector& stage) {
          StateJacobian a;
          InputJacobian b;
          discrete_step(stage.head<kStateSize>(), stage.tail<kInputSize>(), nullptr, &a, &b);
          StageVector v;
          v << a.transpose() * multiplier, b.transpose() * multiplier;
          return v;
        };
        StageVector stage;
        stage << x, input(z, k);
        constexpr double kStep = 1e-5;
        Block curvature;
        for (int i = 0; i < kStage; ++i) {
          StageVector plus = stage, minus = stage;
          plus(i) += kStep;
          minus(i) -= kStep;
          curvature.col(i) = (adjoint(plus) - adjoint(minus)) / (2 * kStep);
        }
        h -= 0.5 * (curvature + curvature.transpose());
      }
      const int size = k < horizon() ? kStage : kStateSize;
      for (int i = 0; i < size; ++i)
        for (int c = 0; c <= i; ++c) values[e++] = h(i, c);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* z, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    states.clear();
    inputs.clear();
    for (int k = 0; k <= horizon(); ++k) states.push_back(node(z, k));
    for (int k = 0; k < horizon(); ++k) inputs.push_back(input(z, k));
  }

 private:
  static constexpr int kStage = kStateSize + kInputSize;
  // One RK4 interval followed by normalisation of the quaternion, and its Jacobians. The RTI
  // defines its defects in error coordinates, which ignore the quaternion's norm, so its
  // dynamics are RK4 modulo that norm; normalising here poses the same problem
  // (RK4 alone drifts the norm by ~1e-7 per interval at 8 rad/s).
  void discrete_step(const State& x, const Input& u, State* next, StateJacobian* a, InputJacobian* b) const {
    State step;
    StateJacobian da;
    InputJacobian db;
    model_.rk4_step_with_sensitivities(x, u, forces_, params_.step, &step, &da, &db);
    const Eigen::Vector4d q = step.tail<4>();
    const double norm = q.norm();
    // d(q/|q|)/dq = (I - q q'/|q|^2)/|q|
    const Eigen::Matrix4d normalize = (Eigen::Matrix4d::Identity() - q * q.transpose() / (norm * norm)) / norm;
    if (next) {
      *next = step;
      next->tail<4>() = q / norm;
    }
    if (a) {
      *a = da;
      a->bottomRows<4>() = normalize * da.bottomRows<4>();
    }
    if (b) {
      *b = db;
      b->bottomRows<4>() = normalize * db.bottomRows<4>();
    }
  }
  int horizon() const { return params_.horizon; }
  State node(const Ipopt::Number* z, int k) const { return Eigen::Map<const State>(z + kStage * k); }
  Input input(const Ipopt::Number* z, int k) const { return Eigen::Map<const Input>(z + kStage * k + kStateSize); }
  // The same weights as Nmpc (eq. (23) and the terminal factor).
  double state_scale(int k) const {
    const double decay = std::exp(-params_.state_decay * k / horizon());
    return k == horizon() ? params_.terminal_factor * decay : decay;
  }
  double input_scale(int k) const { return std::exp(-params_.input_decay * k / horizon()); }

  NmpcParams params_;
  PayloadModel model_;
  std::vector<ReferencePoint> reference_;
  ExternalForces forces_;
  State initial_;
};

}  // namespace

TEST(NmpcVsIpopt, IteratedRtiMatchesTheConvergedOcpSolution) {
  NmpcParams params;
  params.rate_max = 2.0;  // tight enough that rate bounds are active in the optimum
  params.qp.tolerance = 1e-10;  // converge each QP fully: this compares optima, not one RTI step
  const PayloadModel model(params.model);
  const Eigen::Vector3d target(0, 0, 1);
  const std::vector<ReferencePoint> reference(static_cast<size_t>(params.horizon + 1),
                                              ReferencePoint{model.hover_state(target, 0), model.hover_input()});
  ExternalForces forces;
  forces.on_quad = Eigen::Vector3d(0.6, -0.4, 0.2);
  forces.on_payload = Eigen::Vector3d(0.1, 0.2, -0.3);
  State initial = model.hover_state(target + Eigen::Vector3d(0.6, -0.4, 0.3), 0.4);
  initial.segment<3>(index::kQuadVelocity) = initial.segment<3>(index::kPayloadVelocity) = Eigen::Vector3d(0.5, 0.3, 0);

  Nmpc nmpc(params);
  nmpc.set_reference(reference);
  nmpc.set_external_forces(forces);
  nmpc.initialize(initial);
  // Gauss-Newton converges linearly here (large residuals): iterate to a 1e-10 step.
  for (int i = 0; i < 100 && !(i > 0 && nmpc.last_step_norm() < 1e-10); ++i) {
    nmpc.prepare();
    nmpc.feedback(initial);
  }
  ASSERT_LT(nmpc.last_step_norm(), 1e-10);

  Ipopt::SmartPtr<OcpNlp> nlp = new OcpNlp(params, reference, forces, initial);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 3000);
  app->Options()->SetIntegerValue("acceptable_iter", 0);  // no early "acceptable" stop
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("nlp_scaling_method", "none");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  ASSERT_TRUE(status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) << status;

  double input_error = 0, state_error = 0;
  int active = 0;
  for (int k = 0; k < params.horizon; ++k) {
    input_error = std::max(input_error, (nlp->inputs[k] - nmpc.predicted_inputs()[k]).cwiseAbs().maxCoeff());
    active += nlp->inputs[k].tail<3>().cwiseAbs().maxCoeff() > params.rate_max - 1e-6;
  }
  for (int k = 0; k <= params.horizon; ++k)
    state_error = std::max(state_error,
                           state_difference(nlp->states[k], nmpc.predicted_states()[k]).cwiseAbs().maxCoeff());
  std::printf("Ipopt: %d iterations, final cost %.12e; RTI cost %.12e\n", app->Statistics()->IterationCount(),
              app->Statistics()->FinalObjective(), nmpc.cost());
  std::printf("RTI vs Ipopt: max input difference %.2e, max state difference %.2e, %d stages at a rate bound\n",
              input_error, state_error, active);
  EXPECT_GE(active, 3);
  EXPECT_LT(input_error, 1e-6);
  EXPECT_LT(state_error, 1e-7);
  EXPECT_LT(std::abs(app->Statistics()->FinalObjective() - nmpc.cost()), 1e-10 * nmpc.cost());
}
