// StateEstimator on the sensor streams of a simulated flight (tests/flight.hpp):
// defaults, validation, initialisation, the latency rollback against in-order
// feeding, the outlier gate, re-initialisation, staleness, and no allocation per update
// (heap_counter.hpp counts them).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

#include "autotrans/testing/heap_counter.hpp"
#include "flight.hpp"

using namespace autotrans;
using namespace autotrans::state_estimator;


namespace {

const std::vector<test_support::FlightStep>& flight() {
  static const std::vector<test_support::FlightStep> steps = [] {
    test_support::FlightSpec spec;
    spec.duration = 5.0;
    return test_support::fly(spec);
  }();
  return steps;
}

StateEstimatorParams default_params() { return test_support::estimator_params(test_support::nominal_vehicle()); }

// Largest difference over every field of two estimates.
double difference(const VehicleStateEstimate& a, const VehicleStateEstimate& b) {
  double d = std::abs(a.stamp - b.stamp);
  auto v = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) { d = std::max(d, (x - y).cwiseAbs().maxCoeff()); };
  v(a.quad_position, b.quad_position);
  v(a.quad_velocity, b.quad_velocity);
  d = std::max(d, (a.quad_attitude.coeffs() - b.quad_attitude.coeffs()).cwiseAbs().maxCoeff());
  v(a.quad_body_rates, b.quad_body_rates);
  v(a.quad_acceleration, b.quad_acceleration);
  v(a.payload_position, b.payload_position);
  v(a.payload_velocity, b.payload_velocity);
  v(a.payload_acceleration, b.payload_acceleration);
  v(a.cable_direction, b.cable_direction);
  v(a.cable_direction_rate, b.cable_direction_rate);
  v(a.gyro_bias, b.gyro_bias);
  v(a.accel_bias, b.accel_bias);
  v(a.cable_accel_bias, b.cable_accel_bias);
  return d;
}

// Feeds the recorded flight in arrival order up to (excluding) the step at `until`.
std::size_t run_until(StateEstimator& estimator, double until, std::size_t from = 0) {
  const auto& steps = flight();
  std::size_t k = from;
  for (; k < steps.size() && steps[k].time < until; ++k) test_support::feed(estimator, steps[k]);
  return k;
}

}  // namespace

TEST(StateEstimatorParams, DefaultsAreTheSimulatorsNoiseAndTheNominalVehicle) {
  const sim::SimParams sim = test_support::sim_params();
  const vehicle::Vehicle vehicle = test_support::nominal_vehicle();
  const StateEstimatorParams p;
  EXPECT_DOUBLE_EQ(p.imu.gyro_noise_density, sim.imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(p.imu.gyro_bias_walk, sim.imu.gyro_bias_walk);
  EXPECT_DOUBLE_EQ(p.imu.accel_noise_density, sim.imu.accel_noise_density);
  EXPECT_DOUBLE_EQ(p.imu.accel_bias_walk, sim.imu.accel_bias_walk);
  EXPECT_DOUBLE_EQ(p.cable_imu.gyro_noise_density, sim.cable_imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(p.cable_imu.gyro_bias_walk, sim.cable_imu.gyro_bias_walk);
  EXPECT_DOUBLE_EQ(p.cable_imu.accel_noise_density, sim.cable_imu.accel_noise_density);
  EXPECT_DOUBLE_EQ(p.cable_imu.accel_bias_walk, sim.cable_imu.accel_bias_walk);
  EXPECT_DOUBLE_EQ(p.imu_rate_hz, sim.imu.rate_hz);
  EXPECT_DOUBLE_EQ(p.cable_imu_rate_hz, sim.cable_imu.rate_hz);
  EXPECT_DOUBLE_EQ(p.mocap_position_sigma, sim.mocap.position_noise);
  EXPECT_NEAR(p.mocap_attitude_sigma, sim.mocap.attitude_noise, 1e-15);
  EXPECT_GE(p.history_length, 10 * sim.mocap.latency);
  EXPECT_DOUBLE_EQ(p.cable_length, vehicle.cable_length);
  EXPECT_DOUBLE_EQ(p.gravity, vehicle.gravity);
  EXPECT_EQ(p.cable_mount, vehicle.cable_mount);
  EXPECT_NO_THROW(p.validate());
}

TEST(StateEstimatorParams, ValidateNamesTheField) {
  auto message = [](auto change) {
    StateEstimatorParams p;
    change(p);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([](auto& p) { p.mocap_position_sigma = 0; }).find("mocap_position_sigma"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.imu.accel_noise_density = -1; }).find("imu.accel_noise_density"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.cable_imu.gyro_bias_walk = NAN; }).find("cable_imu.gyro_bias_walk"),
            std::string::npos);
  EXPECT_NE(message([](auto& p) { p.quad_gate = -3; }).find("quad_gate"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.history_length = 0; }).find("history_length"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.cable_mount.x() = INFINITY; }).find("cable_mount"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.cable_rate_blend_time = -0.1; }).find("cable_rate_blend_time"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.mount_sigma = -0.01; }).find("mount_sigma"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.mount_sigma = 0.4; }).find("mount_sigma"), std::string::npos);  // >= l/2
  EXPECT_NE(message([](auto& p) { p.cable_length_sigma = NAN; }).find("cable_length_sigma"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.taut_specific_force = -1; }).find("taut_specific_force"), std::string::npos);
  EXPECT_NE(message([](auto& p) { p.payload_settle_sigma = 0; }).find("payload_settle_sigma"), std::string::npos);
  EXPECT_THROW(StateEstimator{[] {
                 StateEstimatorParams p;
                 p.gravity = 0;
                 return p;
               }()},
               std::invalid_argument);
}

TEST(StateEstimator, StartsFromTheFirstMocapSample) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  EXPECT_FALSE(estimator.latest());
  EXPECT_FALSE(estimator.healthy(0.0));
  // The first mocap sample (stamp 0) arrives with the first IMU samples.
  ASSERT_TRUE(steps[0].imu && steps[0].cable_imu && steps[0].mocap);
  estimator.add_imu(*steps[0].imu);
  estimator.add_cable_imu(*steps[0].cable_imu);
  EXPECT_FALSE(estimator.latest());
  const MocapResult r = estimator.add_mocap(*steps[0].mocap);
  EXPECT_EQ(r.quad, MocapVerdict::kInitialised);
  EXPECT_EQ(r.payload, MocapVerdict::kInitialised);
  const std::optional<VehicleStateEstimate> e = estimator.latest();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->quad_position, steps[0].mocap->quad_position);
  EXPECT_EQ(e->payload_position, steps[0].mocap->payload_position);
  EXPECT_EQ(e->quad_velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(e->cable_mount, estimator.params().cable_mount);  // the nominal mount, to be estimated
  // Every stream fresh, but the payload's acceleration not yet known (cable accelerometer
  // bias and mount at their priors): not healthy until the payload has settled.
  const Health started = estimator.health(0.0);
  EXPECT_TRUE(started.initialised && started.imu_fresh && started.cable_imu_fresh && started.quad_mocap_fresh &&
              started.payload_mocap_fresh && started.cable_geometry);
  EXPECT_FALSE(started.payload_settled);
  EXPECT_GT(estimator.payload_acceleration_sigma(), 10 * estimator.params().payload_settle_sigma);
  EXPECT_FALSE(estimator.healthy(0.0));
  // A mocap sample before any IMU sample waits.
  StateEstimator waiting(default_params());
  EXPECT_EQ(waiting.add_mocap(*steps[0].mocap).quad, MocapVerdict::kWaiting);
  EXPECT_FALSE(waiting.latest());
  EXPECT_EQ(waiting.payload_acceleration_sigma(), std::numeric_limits<double>::infinity());
}

// The payload filter settles in hover within 0.3 s (config/sim.yaml's mount offset, the
// model's at the centre of mass), and from then on the estimate stays healthy.
TEST(StateEstimator, HealthyOnceThePayloadHasSettled) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  double settled_at = -1;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    test_support::feed(estimator, steps[k]);
    if (!steps[k].imu) continue;
    const bool healthy = estimator.healthy(steps[k].time);
    if (healthy && settled_at < 0) settled_at = steps[k].time;
    if (settled_at >= 0) {
      EXPECT_TRUE(healthy) << steps[k].time;
    }
  }
  std::printf("healthy from %.3f s on (payload acceleration sigma below %.2f m/s^2)\n", settled_at,
              estimator.params().payload_settle_sigma);
  EXPECT_GT(settled_at, 0.1);
  EXPECT_LT(settled_at, 0.3);
}

// The same samples, motion capture fed (a) at its stamp, in order, and (b) late by
// 4, 23 and 60 ms (rolled back): the final estimates agree to 1e-9 in every field.
TEST(StateEstimator, LateMocapGivesTheSameEstimateAsInOrder) {
  const auto& steps = flight();
  struct Event {
    double key;
    int priority;  // on equal keys: IMU, cable IMU, motion capture
    std::size_t step;
  };
  auto run = [&](double latency, Counters* counters) {
    std::vector<Event> events;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      if (steps[k].imu) events.push_back({steps[k].imu->stamp, 0, k});
      if (steps[k].cable_imu) events.push_back({steps[k].cable_imu->stamp, 1, k});
      if (steps[k].mocap) events.push_back({steps[k].mocap->stamp + latency, 2, k});
    }
    std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
      return a.key < b.key || (a.key == b.key && a.priority < b.priority);
    });
    StateEstimator estimator(default_params());
    for (const Event& e : events) {
      if (e.priority == 0) estimator.add_imu(*steps[e.step].imu);
      if (e.priority == 1) estimator.add_cable_imu(*steps[e.step].cable_imu);
      if (e.priority == 2) estimator.add_mocap(*steps[e.step].mocap);
    }
    *counters = estimator.counters();
    return *estimator.latest();
  };
  Counters in_order_counters;
  const VehicleStateEstimate in_order = run(0.0, &in_order_counters);
  EXPECT_GT(in_order_counters.quad_accepted, 900u);
  EXPECT_GT(in_order_counters.payload_accepted, 900u);
  for (double latency : {0.004, 0.023, 0.06}) {
    Counters counters;
    const VehicleStateEstimate late = run(latency, &counters);
    const double d = difference(late, in_order);
    std::printf("motion capture %.0f ms late vs in order: largest difference %.2e\n", 1e3 * latency, d);
    EXPECT_LT(d, 1e-9) << latency;
    EXPECT_EQ(counters.quad_accepted, in_order_counters.quad_accepted);
    EXPECT_EQ(counters.payload_accepted, in_order_counters.payload_accepted);
    EXPECT_EQ(counters.out_of_window, 0u);
  }
  // Without the motion capture the estimate is elsewhere: the comparison means something.
  StateEstimator imu_only(default_params());
  for (const auto& s : steps) {
    if (s.imu) imu_only.add_imu(*s.imu);
    if (s.cable_imu) imu_only.add_cable_imu(*s.cable_imu);
    if (s.mocap && s.time < 0.01) imu_only.add_mocap(*s.mocap);
  }
  EXPECT_GT(difference(*imu_only.latest(), in_order), 1e-3);
}

TEST(StateEstimator, RejectsAndCountsAJumpOf30cm) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  std::size_t k = run_until(estimator, 3.0);
  const Counters clean = estimator.counters();
  std::printf("clean samples over 3 s: quadrotor %lu accepted %lu rejected, payload %lu accepted %lu rejected\n",
              static_cast<unsigned long>(clean.quad_accepted), static_cast<unsigned long>(clean.quad_rejected),
              static_cast<unsigned long>(clean.payload_accepted), static_cast<unsigned long>(clean.payload_rejected));
  EXPECT_LE(clean.quad_rejected, clean.quad_accepted / 100);
  EXPECT_LE(clean.payload_rejected, clean.payload_accepted / 100);
  // Next samples: the quadrotor's position jumps 0.3 m, then the payload's.
  auto next_mocap = [&]() -> MocapSample {
    for (;; ++k) {
      if (steps[k].imu) estimator.add_imu(*steps[k].imu);
      if (steps[k].cable_imu) estimator.add_cable_imu(*steps[k].cable_imu);
      if (steps[k].mocap) return *steps[k++].mocap;
    }
  };
  MocapSample jump = next_mocap();
  {
    // The innovation's standard deviation along x (position block of H P H^T + R at tau ~ 0).
    const double quad_sigma = std::sqrt(estimator.quad_covariance()(0, 0) + std::pow(estimator.params().mocap_position_sigma, 2));
    const double payload_sigma =
        std::sqrt(estimator.payload_covariance()(0, 0) + std::pow(estimator.params().mocap_position_sigma, 2));
    std::printf("innovation sigma along x: quadrotor %.2f mm, payload %.2f mm; smallest single-axis jump rejected "
                "about %.1f mm and %.1f mm\n",
                1e3 * quad_sigma, 1e3 * payload_sigma, 1e3 * quad_sigma * std::sqrt(estimator.params().quad_gate),
                1e3 * payload_sigma * std::sqrt(estimator.params().payload_gate));
  }
  jump.quad_position.x() += 0.3;
  const VehicleStateEstimate before = *estimator.latest();
  const MocapResult r = estimator.add_mocap(jump);
  EXPECT_EQ(r.quad, MocapVerdict::kRejected);
  EXPECT_EQ(r.payload, MocapVerdict::kAccepted);
  EXPECT_GT(r.quad_distance2, 1e4 * estimator.params().quad_gate);
  EXPECT_EQ(estimator.counters().quad_rejected, clean.quad_rejected + 1);
  EXPECT_EQ(estimator.latest()->quad_position, before.quad_position);  // untouched
  MocapSample payload_jump = next_mocap();
  payload_jump.payload_position.z() -= 0.3;
  const MocapResult rp = estimator.add_mocap(payload_jump);
  EXPECT_EQ(rp.quad, MocapVerdict::kAccepted);
  EXPECT_EQ(rp.payload, MocapVerdict::kRejected);
  EXPECT_EQ(estimator.counters().payload_rejected, clean.payload_rejected + 1);
  // A smaller jump is rejected too: 3 cm is ~40 sigma of the innovation.
  MocapSample small = next_mocap();
  small.quad_position.y() += 0.03;
  EXPECT_EQ(estimator.add_mocap(small).quad, MocapVerdict::kRejected);
  // Clean samples after the jumps pass again.
  for (int n = 0; n < 20; ++n) EXPECT_EQ(estimator.add_mocap(next_mocap()).quad, MocapVerdict::kAccepted);
  EXPECT_TRUE(estimator.healthy(steps[k].time));
}

// A motion capture that really moved by 0.3 m: its samples are rejected for
// mocap_timeout (0.1 s), then the next one re-initialises the pose.
TEST(StateEstimator, ReinitialisesAfterTheTimeoutOfAPersistentJump) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  std::size_t k = run_until(estimator, 3.0);
  const Eigen::Vector3d offset(0.3, 0, 0);
  double first_jump = -1, reinitialised_at = -1;
  int rejected = 0;
  for (; k < steps.size() && steps[k].time < 3.5; ++k) {
    const auto& s = steps[k];
    if (s.imu) estimator.add_imu(*s.imu);
    if (s.cable_imu) estimator.add_cable_imu(*s.cable_imu);
    if (!s.mocap) continue;
    MocapSample m = *s.mocap;
    m.quad_position += offset;
    m.payload_position += offset;
    if (first_jump < 0) first_jump = m.stamp;
    const MocapResult r = estimator.add_mocap(m);
    if (r.quad == MocapVerdict::kRejected) ++rejected;
    if (r.quad == MocapVerdict::kReinitialised && reinitialised_at < 0) reinitialised_at = m.stamp;
  }
  const double truth_x = steps[k].truth.quad_position.x();
  std::printf("persistent 0.3 m jump: %d samples rejected, re-initialised %.3f s after it\n", rejected,
              reinitialised_at - first_jump);
  EXPECT_EQ(estimator.counters().reinitialisations, 2u);  // quadrotor and payload
  // the first sample more than mocap_timeout after the last accepted one (5 ms before the jump)
  EXPECT_GE(reinitialised_at - first_jump, estimator.params().mocap_timeout - 0.005 - 1e-9);
  EXPECT_LE(reinitialised_at - first_jump, estimator.params().mocap_timeout + 1e-9);
  EXPECT_GE(rejected, 19);
  // Following the moved motion capture, within 5 mm.
  EXPECT_NEAR(estimator.latest()->quad_position.x(), truth_x + 0.3, 0.005);
  EXPECT_TRUE(estimator.healthy(steps[k].time));
}

TEST(StateEstimator, UnhealthyWhenMocapOrImuIsStale) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  std::size_t k = run_until(estimator, 3.0);
  double last_mocap = 0;
  for (std::size_t j = 0; j < k; ++j)
    if (steps[j].mocap) last_mocap = steps[j].mocap->stamp;
  EXPECT_TRUE(estimator.healthy(steps[k].time));
  // IMU only from here.
  for (; steps[k].time < 3.2; ++k) {
    if (steps[k].imu) estimator.add_imu(*steps[k].imu);
    if (steps[k].cable_imu) estimator.add_cable_imu(*steps[k].cable_imu);
    const double now = steps[k].time;
    const Health h = estimator.health(now);
    EXPECT_TRUE(h.imu_fresh && h.cable_imu_fresh && h.initialised && h.cable_geometry);
    const double age = now - last_mocap;
    if (age < estimator.params().mocap_timeout - 0.003) {
      EXPECT_TRUE(h.ok()) << "age " << age;
    }
    if (age > estimator.params().mocap_timeout + 0.003) {
      EXPECT_FALSE(h.ok()) << "age " << age;
      EXPECT_FALSE(h.quad_mocap_fresh);
      EXPECT_FALSE(h.payload_mocap_fresh);
    }
  }
  // Back to health with motion capture, then the IMU stops.
  StateEstimator fresh(default_params());
  k = run_until(fresh, 3.0);
  const double last_imu = fresh.latest()->stamp;
  EXPECT_TRUE(fresh.health(last_imu + 0.019).imu_fresh);
  EXPECT_FALSE(fresh.health(last_imu + 0.021).imu_fresh);
  EXPECT_FALSE(fresh.healthy(last_imu + 0.021));
}

TEST(StateEstimator, DropsSamplesOutOfOrderAndOutsideTheHistory) {
  const auto& steps = flight();
  {
    StateEstimator estimator(default_params());
    run_until(estimator, 3.0);
    const Counters before = estimator.counters();
    const MocapResult r = estimator.add_mocap(*steps[1000].mocap);  // 2 s old: before the previous sample
    EXPECT_EQ(r.quad, MocapVerdict::kOutOfOrder);
    EXPECT_EQ(r.payload, MocapVerdict::kOutOfOrder);
    EXPECT_FALSE(estimator.add_imu(*steps[1000].imu));
    EXPECT_FALSE(estimator.add_cable_imu(*steps[1000].cable_imu));
    EXPECT_EQ(estimator.counters().out_of_order, before.out_of_order + 3);
  }
  // From 2 s on, the motion capture arrives `lag` after its stamp (after a gap, so in
  // order): 0.1 s is within the history (1.5 x 0.1 s of samples), 0.2 s is not.
  for (double lag : {0.1, 0.2}) {
    StateEstimator estimator(default_params());
    std::size_t k = run_until(estimator, 2.0);
    std::vector<MocapSample> pending;
    long accepted = 0, out_of_window = 0;
    for (; k < steps.size() && steps[k].time < 3.0; ++k) {
      const auto& s = steps[k];
      if (s.imu) estimator.add_imu(*s.imu);
      if (s.cable_imu) estimator.add_cable_imu(*s.cable_imu);
      if (s.mocap && s.mocap->stamp > 2.0) pending.push_back(*s.mocap);
      while (!pending.empty() && pending.front().stamp + lag <= s.time + 1e-9) {
        const MocapResult r = estimator.add_mocap(pending.front());
        pending.erase(pending.begin());
        accepted += (r.quad == MocapVerdict::kAccepted) + (r.payload == MocapVerdict::kAccepted);
        out_of_window += (r.quad == MocapVerdict::kOutOfWindow) + (r.payload == MocapVerdict::kOutOfWindow);
      }
    }
    std::printf("motion capture %.1f s late: %ld parts accepted, %ld out of the history\n", lag, accepted, out_of_window);
    if (lag < 0.15) {
      EXPECT_GT(accepted, 2 * 150);
      EXPECT_EQ(out_of_window, 0);
    } else {
      EXPECT_EQ(accepted, 0);
      EXPECT_GT(out_of_window, 2 * 150);
      EXPECT_EQ(static_cast<long>(estimator.counters().out_of_window), out_of_window);
    }
  }
}

TEST(StateEstimator, UpdatesAllocateNothing) {
  StateEstimator estimator(default_params());
  const auto& steps = flight();
  std::size_t k = run_until(estimator, 1.0);
  const long before = autotrans::testing::heap_allocations();
  long calls = 0;
  for (; steps[k].time < 2.0; ++k) {
    test_support::feed(estimator, steps[k]);
    const std::optional<VehicleStateEstimate> e = estimator.latest();
    calls += e && estimator.healthy(steps[k].time) ? 1 : 0;
  }
  EXPECT_GT(calls, 900);
  EXPECT_EQ(autotrans::testing::heap_allocations() - before, 0);
}

// Settling is a start's, not a flight condition: the payload's acceleration sigma grows
// with the cable accelerometer's reading, so a hard push on the payload (3 N for 0.4 s,
// 1.1 g on it, its first 90 ms unseen by motion capture) lifts it past
// payload_settle_sigma; the state stays published throughout, as the controllers need it
// most then. (Before the latch, state was withheld from the push's first sample in the
// stack's flight: found by conformance_tracking_handshake.)
TEST(StateEstimator, StaysSettledWhenThePayloadIsPushedHard) {
  test_support::FlightSpec spec;
  spec.duration = 5.0;
  spec.push_start = 3.0;
  spec.push_duration = 0.4;
  spec.push_force = Eigen::Vector3d(0, 3.0, 0);
  const auto steps = test_support::fly(spec);
  // The push lifts the sigma from about 0.021 to 0.027 m/s^2 here (in the stack's flight
  // with the NMPC it passed the default 0.1); a limit between the two shows the rule.
  StateEstimatorParams params = default_params();
  params.payload_settle_sigma = 0.024;
  StateEstimator estimator(params);
  double largest_sigma_in_push = 0, smallest_sigma_before = 1e9;
  long unhealthy = 0, settled_steps = 0;
  for (const auto& step : steps) {
    // Motion capture misses the payload's first 90 ms of the push (its markers occluded
    // by the hand; within timeout.mocap_s): the payload filter runs on its IMU alone.
    test_support::FlightStep fed = step;
    if (step.time >= spec.push_start && step.time < spec.push_start + 0.09) fed.mocap.reset();
    test_support::feed(estimator, fed);
    if (step.time < 2.5) continue;  // settled by then at this limit
    const Health h = estimator.health(step.time);
    if (!h.ok()) ++unhealthy;
    settled_steps += h.payload_settled;
    if (step.time >= spec.push_start && step.time < spec.push_start + spec.push_duration)
      largest_sigma_in_push = std::max(largest_sigma_in_push, estimator.payload_acceleration_sigma());
    if (step.time < spec.push_start) smallest_sigma_before = std::min(smallest_sigma_before, estimator.payload_acceleration_sigma());
  }
  std::printf("push 3 N for 0.4 s: payload acceleration sigma %.4f m/s^2 at least before it, up to %.4f in it (settle "
              "limit %.3f); %ld steps after 2.5 s not healthy\n", smallest_sigma_before, largest_sigma_in_push,
              estimator.params().payload_settle_sigma, unhealthy);
  EXPECT_GT(largest_sigma_in_push, estimator.params().payload_settle_sigma);  // what the latch is for
  EXPECT_EQ(unhealthy, 0);
  EXPECT_EQ(settled_steps, static_cast<long>(std::count_if(steps.begin(), steps.end(),
                                                           [](const auto& s) { return s.time >= 2.5; })));
}
