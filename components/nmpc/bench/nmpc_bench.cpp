// Times one real-time iteration (prepare + feedback) of the NMPC at N = 20 in closed loop
// with its own model as the plant (RK4 at 1 ms, controller at 100 Hz). Every 2 s the plant
// is kicked to a random offset (up to 0.6 m, 1 m/s) from hover so that transients with
// active input bounds are part of the sample. Prints median, p99 and max in microseconds.
//   usage: nmpc_bench [steps=5000]
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#include "autotrans/nmpc/nmpc.hpp"

using namespace autotrans::nmpc;

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 5000;
  const NmpcParams params;
  const PayloadModel plant(params.model);
  Nmpc nmpc(params);
  const Eigen::Vector3d target(0, 0, 1);
  const std::vector<ReferencePoint> reference(static_cast<size_t>(params.horizon + 1),
                                              ReferencePoint{plant.hover_state(target, 0), plant.hover_input()});
  ExternalForces forces;
  forces.on_quad = Eigen::Vector3d(0.5, -0.3, 0.0);
  nmpc.set_reference(reference);
  nmpc.set_external_forces(forces);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uniform(-1, 1);
  auto kicked = [&]() {
    State x = plant.hover_state(target + 0.6 * Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)) / std::sqrt(3.0),
                                0.5 * uniform(rng));
    const Eigen::Vector3d v(uniform(rng), uniform(rng), uniform(rng));
    x.segment<3>(index::kQuadVelocity) = v / std::sqrt(3.0);
    x.segment<3>(index::kPayloadVelocity) = v / std::sqrt(3.0);
    return x;
  };
  State x = kicked();
  nmpc.initialize(x);
  nmpc.prepare();

  constexpr double kControlPeriod = 0.01, kPlantStep = 0.001;
  std::vector<double> micros;
  micros.reserve(static_cast<size_t>(steps));
  std::vector<double> feedback_micros, cpu_micros;
  cpu_micros.reserve(static_cast<size_t>(steps));
  feedback_micros.reserve(static_cast<size_t>(steps));
  long qp_iterations = 0;
  int bound_hits = 0, not_converged = 0;
  using Clock = std::chrono::steady_clock;
  auto micros_between = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  // CPU time of this thread: on a loaded machine it excludes time the thread was preempted.
  auto thread_cpu_micros = []() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
  };
  for (int i = 0; i < steps; ++i) {
    if (i > 0 && i % 200 == 0) x = kicked();
    const auto t_feedback = Clock::now();
    const double cpu_feedback = thread_cpu_micros();
    const Input u = nmpc.feedback(x);
    const double feedback_us = micros_between(t_feedback, Clock::now());
    const double feedback_cpu_us = thread_cpu_micros() - cpu_feedback;
    qp_iterations += nmpc.last_qp_result().iterations;
    not_converged += !nmpc.last_qp_result().converged;
    bound_hits += (u(0) < params.thrust_min + 0.05 || u(0) > params.thrust_max - 0.05 ||
                   u.tail<3>().cwiseAbs().maxCoeff() > params.rate_max - 0.05);
    for (int j = 0; j < 10; ++j) x = plant.rk4_step(x, u, forces, kPlantStep);
    nmpc.shift(kControlPeriod);
    nmpc.set_reference(reference);
    // One RTI step = this feedback + the preparation for the next sample.
    const auto t_prepare = Clock::now();
    const double cpu_prepare = thread_cpu_micros();
    nmpc.prepare();
    micros.push_back(feedback_us + micros_between(t_prepare, Clock::now()));
    cpu_micros.push_back(feedback_cpu_us + thread_cpu_micros() - cpu_prepare);
    feedback_micros.push_back(feedback_us);
  }
  std::vector<double> sorted = micros;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) { return sorted[static_cast<size_t>(q * (sorted.size() - 1))]; };
  std::printf("nmpc_bench: %d RTI steps (prepare + feedback), N = %d, step %.3f s\n", steps, params.horizon, params.step);
  std::printf("  wall time: median %.1f us   p99 %.1f us   max %.1f us\n", quantile(0.5), quantile(0.99), sorted.back());
  std::sort(cpu_micros.begin(), cpu_micros.end());
  std::printf("  thread CPU time: median %.1f us   p99 %.1f us\n", cpu_micros[cpu_micros.size() / 2],
              cpu_micros[static_cast<size_t>(0.99 * (cpu_micros.size() - 1))]);
  std::sort(feedback_micros.begin(), feedback_micros.end());
  std::printf("  feedback phase alone: median %.1f us\n", feedback_micros[feedback_micros.size() / 2]);
  std::printf("  mean QP iterations %.2f, QPs not converged %d, steps with an input at a bound %d\n",
              static_cast<double>(qp_iterations) / steps, not_converged, bound_hits);
  return 0;
}
