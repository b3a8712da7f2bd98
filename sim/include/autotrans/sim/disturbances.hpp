// Wind: a mean vector plus Dryden-form turbulence, world frame, m/s.
//
// Each axis carries a first-order Gauss-Markov gust, the exact discretisation of the
// Dryden longitudinal shaping filter H(s) = sigma sqrt(2 L / (pi V)) / (1 + (L/V) s):
//     g_{k+1} = a g_k + sigma sqrt(1 - a^2) w_k,   a = exp(-V dt / L),   w_k ~ N(0, 1),
// so each gust component is stationary with standard deviation sigma and correlation
// time L / V, where V = max(|mean|, 1 m/s) is the airspeed the eddies are carried at.
// (Dryden's lateral and vertical spectra are second order; this model uses the
// first-order form on all three axes — stated, not hidden.)
#pragma once

#include <Eigen/Core>
#include <random>

namespace autotrans::sim {

struct WindParams {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m/s
  double gust_sigma = 0;                           // m/s, per axis
  double gust_length = 20.0;                       // L, m
};

class Wind {
 public:
  Wind(const WindParams& params, uint64_t seed);
  // Advances the gust state by dt and returns the wind velocity.
  Eigen::Vector3d step(double dt);
  const Eigen::Vector3d& gust() const { return gust_; }
  double correlation_time() const;

 private:
  WindParams params_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
};

}  // namespace autotrans::sim
