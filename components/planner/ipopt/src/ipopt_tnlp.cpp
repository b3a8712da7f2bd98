#include "ipopt_tnlp.hpp"

namespace autotrans::planner {

namespace {
// Ipopt treats bounds beyond +-1e19 (nlp_upper/lower_bound_inf) as absent.
constexpr double kNoBound = 2e19;
}  // namespace

MincoTnlp::MincoTnlp(const IpoptProblem& problem)
    : nlp_(problem),
      initial_x_(nlp_.pack(problem.initial_points, problem.initial_durations)),
      final_x_(initial_x_) {}

bool MincoTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                             Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = nlp_.variables();
  m = nlp_.constraints();
  nnz_jac_g = n * m;
  nnz_h_lag = 0;
  index_style = C_STYLE;
  return true;
}

bool MincoTnlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  const int interior = n - nlp_.pieces();
  for (int k = 0; k < n; ++k) {
    x_l[k] = k < interior ? -kNoBound : nlp_.min_duration();
    x_u[k] = kNoBound;
  }
  for (int r = 0; r < m; ++r) {
    g_l[r] = -kNoBound;
    g_u[r] = 0.0;
  }
  return true;
}

bool MincoTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                   Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                                   bool init_lambda, Ipopt::Number*) {
  if (!init_x || init_z || init_lambda) return false;  // only a primal guess is known
  Eigen::Map<Eigen::VectorXd>(x, n) = initial_x_;
  return true;
}

bool MincoTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  return nlp_.objective(x, obj_value);
}

bool MincoTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  return nlp_.objective_gradient(x, grad_f);
}

bool MincoTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                       Ipopt::Number* g) {
  return nlp_.constraint_values(x, g);
}

bool MincoTnlp::eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
                           Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                           Ipopt::Number* values) {
  if (values == nullptr) {
    for (int r = 0, entry = 0; r < m; ++r) {
      for (int k = 0; k < n; ++k, ++entry) {
        iRow[entry] = r;
        jCol[entry] = k;
      }
    }
    return true;
  }
  return nlp_.constraint_jacobian(x, values);
}

bool MincoTnlp::eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number, Ipopt::Index,
                       const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index*, Ipopt::Index*,
                       Ipopt::Number*) {
  return false;
}

void MincoTnlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                  const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                                  const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                                  const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  final_x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
}

}  // namespace autotrans::planner
