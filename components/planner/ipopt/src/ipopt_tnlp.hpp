#pragma once
// Ipopt's TNLP view of MincoNlp (minco_nlp.hpp): bounds (T_i >= min_duration, every
// constraint c <= 0), the starting point, a dense Jacobian in row-major order, and the
// final iterate. No Hessian: the solver is run with hessian_approximation
// limited-memory, so eval_h reports false.
#include <IpTNLP.hpp>

#include <Eigen/Core>

#include "minco_nlp.hpp"

namespace autotrans::planner {

class MincoTnlp : public Ipopt::TNLP {
 public:
  // problem.validate() must have passed.
  explicit MincoTnlp(const IpoptProblem& problem);

  MincoNlp& nlp() { return nlp_; }
  // Last x handed to finalize_solution (the initial guess before a solve).
  const Eigen::VectorXd& final_x() const { return final_x_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  // values == nullptr: the structure (every entry, row-major); else the values.
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  MincoNlp nlp_;
  Eigen::VectorXd initial_x_;
  Eigen::VectorXd final_x_;
};

}  // namespace autotrans::planner
