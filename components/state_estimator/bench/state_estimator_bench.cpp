// Times StateEstimator updates on a synthetic hover with config/sim.yaml's sensor
// noise: quadrotor IMU at 500 Hz, cable IMU at 250 Hz, motion capture at 200 Hz
// arriving `latency` after its stamp (rollback over the IMU samples since). Not a test.
//
// Two measurements of the same recorded sample streams:
//  * wall clock per call (steady_clock around each call): median, p99, max;
//  * thread CPU time (CLOCK_THREAD_CPUTIME_ID, which preemption does not inflate) of
//    whole replays, the best of 5 (interleaved): quadrotor IMU alone (+ the first motion
//    capture sample, which starts the filter), + the cable IMU, + every motion capture
//    sample; the differences divided by the counts are the mean costs per call.
// Usage: state_estimator_bench [simulated seconds per latency, default 60]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "autotrans/state_estimator/state_estimator.hpp"

using namespace autotrans::state_estimator;

namespace {

struct Event {
  enum Kind { kImu, kCableImu, kMocap } kind;
  ImuSample imu;
  MocapSample mocap;
};

// Arrival order: IMU samples at their stamps, motion capture `latency` after its own.
std::vector<Event> record(const StateEstimatorParams& params, double latency, double duration) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto noise = [&](double sigma) { return Eigen::Vector3d(sigma * normal(random), sigma * normal(random), sigma * normal(random)); };
  const double g = params.gravity, step = 0.001;
  const Eigen::Vector3d quad(0, 0, 1.0 + params.cable_length), payload(0, 0, 1.0);
  const long latency_steps = std::lround(latency / step), steps = std::lround(duration / step);
  std::vector<Event> events, pending;
  for (long k = 0; k < steps; ++k) {
    const double time = static_cast<double>(k) * step;
    if (k % 2 == 0)
      events.push_back({Event::kImu,
                        {time, noise(1.7e-4 * std::sqrt(500.0)), Eigen::Vector3d(0, 0, g) + noise(2e-3 * std::sqrt(500.0))},
                        {}});
    if (k % 4 == 0)
      events.push_back({Event::kCableImu,
                        {time, noise(1.7e-4 * std::sqrt(250.0)), Eigen::Vector3d(0, 0, g) + noise(2e-3 * std::sqrt(250.0))},
                        {}});
    if (k % 5 == 0) {
      Event e{Event::kMocap, {}, {}};
      e.mocap.stamp = time;
      e.mocap.quad_position = quad + noise(5e-4);
      e.mocap.quad_attitude = so3_exp(noise(3.49e-3));
      e.mocap.payload_position = payload + noise(5e-4);
      pending.push_back(e);
    }
    while (!pending.empty() && std::lround(pending.front().mocap.stamp / step) + latency_steps <= k) {
      events.push_back(pending.front());
      pending.erase(pending.begin());
    }
  }
  return events;
}

double thread_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Thread CPU time of replaying the events of the given kinds (and the first motion
// capture sample always).
double replay_cpu(const StateEstimatorParams& params, const std::vector<Event>& events, bool cable, bool mocap,
                  double& checksum) {
  {
    StateEstimator estimator(params);
    bool first_mocap = true;
    const double start = thread_seconds();
    for (const Event& e : events) {
      if (e.kind == Event::kImu) estimator.add_imu(e.imu);
      if (e.kind == Event::kCableImu && cable) estimator.add_cable_imu(e.imu);
      if (e.kind == Event::kMocap && (mocap || first_mocap)) {
        estimator.add_mocap(e.mocap);
        first_mocap = false;
      }
    }
    const double seconds = thread_seconds() - start;
    if (const auto x = estimator.latest()) checksum += x->quad_position.z();
    return seconds;
  }
}

void report(const char* name, std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]; };
  std::printf("  %-26s %7zu calls: median %6.2f us, p99 %7.2f us, max %8.2f us\n", name, v.size(), at(0.5), at(0.99),
              v.back());
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 60.0;
  const StateEstimatorParams params;  // config/sim.yaml noise, config/vehicle.yaml geometry
  for (double latency : {0.004, 0.023}) {
    const std::vector<Event> events = record(params, latency, duration);
    long n_imu = 0, n_cable = 0, n_mocap = 0;
    for (const Event& e : events) (e.kind == Event::kImu ? n_imu : e.kind == Event::kCableImu ? n_cable : n_mocap)++;
    // Wall clock per call.
    std::vector<double> imu, cable, mocap, latest;
    double checksum = 0;
    {
      StateEstimator estimator(params);
      using clock = std::chrono::steady_clock;
      auto us = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); };
      for (const Event& e : events) {
        const bool record_it = (e.kind == Event::kMocap ? e.mocap.stamp : e.imu.stamp) > 1.0;
        const auto a = clock::now();
        if (e.kind == Event::kImu) estimator.add_imu(e.imu);
        if (e.kind == Event::kCableImu) estimator.add_cable_imu(e.imu);
        if (e.kind == Event::kMocap) checksum += estimator.add_mocap(e.mocap).quad_distance2;
        const auto b = clock::now();
        if (record_it) (e.kind == Event::kImu ? imu : e.kind == Event::kCableImu ? cable : mocap).push_back(us(a, b));
        if (e.kind == Event::kImu && record_it) {
          const auto c = clock::now();
          const std::optional<VehicleStateEstimate> x = estimator.latest();
          const auto d = clock::now();
          latest.push_back(us(c, d));
          if (x) checksum += x->quad_position.z();
        }
      }
      const Counters& c = estimator.counters();
      if (c.quad_accepted + 10 < c.mocap || c.payload_accepted + 10 < c.mocap)
        std::printf("warning: %lu and %lu of %lu motion capture samples accepted\n",
                    static_cast<unsigned long>(c.quad_accepted), static_cast<unsigned long>(c.payload_accepted),
                    static_cast<unsigned long>(c.mocap));
    }
    // Thread CPU of whole replays.
    // Interleaved, so that the three see the same machine; the best of each.
    const int repeats = 5;
    double t_imu = 1e30, t_cable = 1e30, t_all = 1e30;
    for (int r = 0; r < repeats; ++r) {
      t_imu = std::min(t_imu, replay_cpu(params, events, false, false, checksum));
      t_cable = std::min(t_cable, replay_cpu(params, events, true, false, checksum));
      t_all = std::min(t_all, replay_cpu(params, events, true, true, checksum));
    }
    std::printf("StateEstimator, motion capture %.0f ms late, %.0f s simulated (checksum %.6g)\n", 1e3 * latency, duration,
                checksum);
    std::printf(" wall clock per call:\n");
    report("add_imu", imu);
    report("add_cable_imu", cable);
    report("add_mocap (with rollback)", mocap);
    report("latest()", latest);
    std::printf(" thread CPU, mean per call (best of %d interleaved replays): add_imu %.2f us, add_cable_imu %.2f us, "
                "add_mocap %.2f us; all updates %.2f%% of one core\n",
                repeats, 1e6 * t_imu / static_cast<double>(n_imu), 1e6 * (t_cable - t_imu) / static_cast<double>(n_cable),
                1e6 * (t_all - t_cable) / static_cast<double>(n_mocap), 100.0 * t_all / duration);
  }
  return 0;
}
