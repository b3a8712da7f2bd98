// Times one ExternalForceEstimator::update (filters, 20-sample window, L-BFGS warm
// start) on noisy hover measurements with a step in the external force. Not a test.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "autotrans/estimator/external_force_estimator.hpp"

int main() {
  using namespace autotrans::estimator;
  ExternalForceEstimatorParams params;
  // config/vehicle.yaml
  params.window.quad_mass = 1.150;
  params.window.payload_mass = 0.283;
  const double rpm = 2 * M_PI / 60;
  params.propeller = {8.98132e-9 / (rpm * rpm), 1.3e-10 / (rpm * rpm), 0.26, M_PI / 4, 2e-5, 0.0333, 1200 * rpm, 45000 * rpm};
  ExternalForceEstimator estimator(params);
  std::mt19937_64 random(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto vector_noise = [&](double sigma) { return Eigen::Vector3d(sigma * noise(random), sigma * noise(random), sigma * noise(random)); };
  const int warmup = 500, runs = 20000;
  std::vector<double> microseconds;
  microseconds.reserve(runs);
  double iterations = 0, checksum = 0;
  int most_iterations = 0;
  for (int k = 0; k < warmup + runs; ++k) {
    const bool loaded = (k / 300) % 2 == 1;  // the added weight on and off every 3 s
    const double weight = 1.433 * 9.81 + (loaded ? 0.49 : 0.0);
    ForceSample sample;
    sample.quad_acceleration = vector_noise(0.05);
    sample.payload_acceleration = vector_noise(0.05);
    sample.cable_direction = (-Eigen::Vector3d::UnitZ() + vector_noise(0.002)).normalized();
    sample.rotor_speeds.setConstant(std::sqrt(weight / (4 * params.propeller.thrust_coefficient)));
    sample.rotor_speeds += 3.0 * Eigen::Vector4d(noise(random), noise(random), noise(random), noise(random));
    const auto start = std::chrono::steady_clock::now();
    const ExternalForces& f = estimator.update(sample);
    const auto stop = std::chrono::steady_clock::now();
    checksum += f.quad.z();
    if (k < warmup) continue;
    microseconds.push_back(std::chrono::duration<double, std::micro>(stop - start).count());
    iterations += estimator.last_result().iterations;
    most_iterations = std::max(most_iterations, estimator.last_result().iterations);
  }
  std::sort(microseconds.begin(), microseconds.end());
  std::printf("ExternalForceEstimator::update (window %d) over %d calls: median %.1f us, p99 %.1f us, p99.9 %.1f us, "
              "max %.1f us (includes preemption); "
              "L-BFGS iterations per update: mean %.1f, most %d (checksum %.3g)\n",
              params.window.size, runs, microseconds[runs / 2], microseconds[runs * 99 / 100], microseconds[runs * 999 / 1000], microseconds.back(),
              iterations / runs, most_iterations, checksum);
  return 0;
}
