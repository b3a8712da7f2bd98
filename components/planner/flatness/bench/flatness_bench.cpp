// Throughput of the flatness map and penalties on random degree-7 samples.
// Usage: flatness_bench [samples]   (default 200000). Prints ns per call.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "autotrans/planner/flatness.hpp"
#include "autotrans/planner/penalties.hpp"
#include "../tests/random_trajectory.hpp"

namespace {

template <typename Body>
double nanoseconds_per_call(int samples, Body&& body) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < samples; ++i) body(i);
  const auto stop = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(stop - start).count() / samples;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace autotrans::planner;
  const int samples = argc > 1 ? std::atoi(argv[1]) : 200000;
  if (samples <= 0) {
    std::fprintf(stderr, "samples must be > 0\n");
    return 2;
  }
  std::vector<PayloadDerivatives> states;
  constexpr int kDistinct = 1024;
  states.reserve(kDistinct);
  for (int i = 0; i < kDistinct; ++i) {
    states.push_back(testing::RandomTrajectory(i, 5.0).sample((i % 97) / 97.0));
  }
  const FlatnessMap map(SystemParams{});
  const FeasibilityPenalty penalty(SystemParams{}, FeasibilityLimits{}, FeasibilityWeights{});
  FlatStateGradient upstream;
  upstream.thrust_vector = Eigen::Vector3d(0.1, -0.2, 0.3);
  upstream.quadrotor_position = Eigen::Vector3d(0.5, 0.1, -0.4);
  PayloadGradient gradient;
  Eigen::Vector3d gv = Eigen::Vector3d::Zero(), ga = gv, gj = gv, gs = gv;
  double sink = 0.0;

  const double forward_ns = nanoseconds_per_call(
      samples, [&](int i) { sink += map.forward(states[i % kDistinct]).collective_thrust; });
  const double thrust_ns = nanoseconds_per_call(samples, [&](int i) {
    const PayloadDerivatives& d = states[i % kDistinct];
    sink += map.thrust_vector(d.acceleration, d.jerk, d.snap).z();
  });
  const double backward_ns = nanoseconds_per_call(
      samples, [&](int i) { map.backward(states[i % kDistinct], upstream, gradient); });
  const double penalty_ns = nanoseconds_per_call(
      samples, [&](int i) { sink += penalty.evaluate(states[i % kDistinct], gv, ga, gj, gs); });

  std::printf("samples %d\n", samples);
  std::printf("forward (full state, attitude, rates)  %8.1f ns/call\n", forward_ns);
  std::printf("thrust_vector                          %8.1f ns/call\n", thrust_ns);
  std::printf("backward                               %8.1f ns/call\n", backward_ns);
  std::printf("FeasibilityPenalty::evaluate           %8.1f ns/call\n", penalty_ns);
  std::printf("checksum %.6g\n", sink + gradient.snap.sum() + gs.sum());
  return 0;
}
