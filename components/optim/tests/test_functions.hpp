#pragma once
// Cost functions with known minimisers for the L-BFGS tests (allocation-free).
#include <Eigen/Core>

namespace autotrans::optim::test {

// f = 0.5 (x - centre)' A (x - centre), A symmetric positive definite; minimiser centre.
// Written around the centre so that f itself goes to 0 and keeps full relative precision
// (0.5 x'Ax - b'x would bottom out at rounding of |f*| long before |x - x*| = 1e-8).
struct Quadratic {
  Eigen::MatrixXd a;
  Eigen::VectorXd centre;
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
    g.noalias() = a * (x - centre);
    return 0.5 * (x - centre).dot(g);
  }
};

// Extended Rosenbrock: sum over pairs (x_{2i}, x_{2i+1}) of
// 100 (x_{2i+1} - x_{2i}^2)^2 + (1 - x_{2i})^2; unique minimiser x = 1.
struct Rosenbrock {
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
    double value = 0.0;
    for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
      const double bend = x(i + 1) - x(i) * x(i);
      const double offset = 1.0 - x(i);
      value += 100.0 * bend * bend + offset * offset;
      g(i) = -400.0 * bend * x(i) - 2.0 * offset;
      g(i + 1) = 200.0 * bend;
    }
    return value;
  }
};

}  // namespace autotrans::optim::test
