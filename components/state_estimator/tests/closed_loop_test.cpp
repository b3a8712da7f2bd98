// Closed loop against the simulator (tests/flight.hpp: config/sim.yaml's noise,
// latency, drag and offset cable mount; a 1.5 m/s circle that sets the payload
// swinging). The estimator receives only the quadrotor IMU, the cable IMU and the
// motion capture part of the measured state (quadrotor position and attitude, payload
// position, stamp); its estimate at each IMU stamp is compared with the exact state
// at that time. So is what a controller would get from motion capture alone: the
// newest sample, velocities and rates by backward differences, accelerations by
// second differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flight.hpp"

using namespace autotrans;
using namespace autotrans::state_estimator;

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kSettle = 3.0;  // s, errors counted from here (the circle starts at 1 s)

struct Rms {
  double sum = 0;
  long count = 0;
  void add(double error) {
    sum += error * error;
    ++count;
  }
  double value() const { return count ? std::sqrt(sum / count) : 0.0; }
};

struct Mean {
  double sum = 0;
  long count = 0;
  void add(double x) {
    sum += x;
    ++count;
  }
  double value() const { return count ? sum / count : 0.0; }
};

// RMS of the error norms, over the IMU stamps after kSettle.
struct Errors {
  Rms quad_position, quad_velocity, attitude_deg, body_rates, quad_acceleration;
  Rms payload_position, payload_velocity, payload_acceleration;
  Rms cable_deg, cable_rate;                  // against the true cable (true mount)
  Rms cable_nominal_deg, cable_rate_nominal;  // against the nominal-mount cable of the true positions
};

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return kDeg * std::atan2(a.cross(b).norm(), a.dot(b));
}

// The cable of the nominal mount, from exact positions and velocities.
void nominal_cable(const sim::StateEstimate& t, const Eigen::Vector3d& mount, Eigen::Vector3d& rho,
                   Eigen::Vector3d& rate) {
  const Eigen::Vector3d d = t.payload_position - (t.quad_position + t.quad_attitude * mount);
  const Eigen::Vector3d d_dot = t.payload_velocity - (t.quad_velocity + t.quad_attitude * t.body_rates.cross(mount));
  rho = d.normalized();
  rate = (d_dot - rho * rho.dot(d_dot)) / d.norm();
}

void add_errors(Errors& e, const sim::StateEstimate& truth, const Eigen::Vector3d& mount,
                const Eigen::Vector3d& quad_position, const Eigen::Vector3d& quad_velocity,
                const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rates,
                const Eigen::Vector3d& quad_acceleration, const Eigen::Vector3d& payload_position,
                const Eigen::Vector3d& payload_velocity, const Eigen::Vector3d& payload_acceleration,
                const Eigen::Vector3d& cable, const Eigen::Vector3d& cable_rate) {
  e.quad_position.add((quad_position - truth.quad_position).norm());
  e.quad_velocity.add((quad_velocity - truth.quad_velocity).norm());
  e.attitude_deg.add(kDeg * truth.quad_attitude.angularDistance(attitude));
  e.body_rates.add((body_rates - truth.body_rates).norm());
  e.quad_acceleration.add((quad_acceleration - truth.quad_acceleration).norm());
  e.payload_position.add((payload_position - truth.payload_position).norm());
  e.payload_velocity.add((payload_velocity - truth.payload_velocity).norm());
  e.payload_acceleration.add((payload_acceleration - truth.payload_acceleration).norm());
  e.cable_deg.add(angle_deg(cable, truth.cable_direction));
  e.cable_rate.add((cable_rate - truth.cable_direction_rate).norm());
  Eigen::Vector3d rho, rate;
  nominal_cable(truth, mount, rho, rate);
  e.cable_nominal_deg.add(angle_deg(cable, rho));
  e.cable_rate_nominal.add((cable_rate - rate).norm());
}

void print(const char* name, const Errors& e) {
  std::printf(
      "%-22s quad p %.2f mm, v %.4f m/s, att %.3f deg, rates %.4f rad/s, a %.3f m/s^2 | payload p %.2f mm, v %.4f m/s, "
      "a %.3f m/s^2 | cable %.3f deg (nominal-mount %.3f deg), rate %.4f 1/s (nominal-mount %.4f 1/s)\n",
      name, 1e3 * e.quad_position.value(), e.quad_velocity.value(), e.attitude_deg.value(), e.body_rates.value(),
      e.quad_acceleration.value(), 1e3 * e.payload_position.value(), e.payload_velocity.value(),
      e.payload_acceleration.value(), e.cable_deg.value(), e.cable_nominal_deg.value(), e.cable_rate.value(),
      e.cable_rate_nominal.value());
}

struct FlightErrors {
  Errors estimator, naive;
  Counters counters;
  double largest_swing_deg = 0, max_payload_speed = 0;
  long unhealthy = 0;
  Mean quad_nis, payload_nis;  // squared Mahalanobis distances of the accepted samples
};

FlightErrors evaluate(const std::vector<test_support::FlightStep>& steps, const StateEstimatorParams& params) {
  StateEstimator estimator(params);
  const Eigen::Vector3d mount = params.cable_mount;
  FlightErrors run;
  // Motion capture alone: the newest three samples.
  std::vector<MocapSample> mocap;
  Eigen::Vector3d naive_quad_v = Eigen::Vector3d::Zero(), naive_payload_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d naive_quad_a = Eigen::Vector3d::Zero(), naive_payload_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d naive_rates = Eigen::Vector3d::Zero(), naive_cable_rate = Eigen::Vector3d::Zero();
  for (const test_support::FlightStep& step : steps) {
    if (step.imu) estimator.add_imu(*step.imu);
    if (step.cable_imu) estimator.add_cable_imu(*step.cable_imu);
    if (step.mocap) {
      const MocapResult r = estimator.add_mocap(*step.mocap);
      if (r.quad == MocapVerdict::kAccepted && step.time >= kSettle) run.quad_nis.add(r.quad_distance2);
      if (r.payload == MocapVerdict::kAccepted && step.time >= kSettle) run.payload_nis.add(r.payload_distance2);
    }
    if (step.mocap) {
      mocap.push_back(*step.mocap);
      if (mocap.size() > 3) mocap.erase(mocap.begin());
      if (mocap.size() == 3) {
        const MocapSample &m0 = mocap[0], &m1 = mocap[1], &m2 = mocap[2];
        const double h1 = m1.stamp - m0.stamp, h2 = m2.stamp - m1.stamp;
        naive_quad_v = (m2.quad_position - m1.quad_position) / h2;
        naive_payload_v = (m2.payload_position - m1.payload_position) / h2;
        naive_quad_a = (naive_quad_v - (m1.quad_position - m0.quad_position) / h1) / (0.5 * (h1 + h2));
        naive_payload_a = (naive_payload_v - (m1.payload_position - m0.payload_position) / h1) / (0.5 * (h1 + h2));
        naive_rates = so3_log(m1.quad_attitude.conjugate() * m2.quad_attitude) / h2;
        const Eigen::Vector3d r1 = (m1.payload_position - m1.quad_position - m1.quad_attitude * mount).normalized();
        const Eigen::Vector3d r2 = (m2.payload_position - m2.quad_position - m2.quad_attitude * mount).normalized();
        naive_cable_rate = (r2 - r1) / h2;
      }
    }
    if (!step.imu || step.time < kSettle) continue;
    const std::optional<VehicleStateEstimate> e = estimator.latest();
    EXPECT_TRUE(e);
    if (!e) continue;
    EXPECT_EQ(e->stamp, step.time);
    if (!estimator.healthy(step.time)) ++run.unhealthy;
    const sim::StateEstimate& t = step.truth;
    run.largest_swing_deg = std::max(run.largest_swing_deg, angle_deg(t.cable_direction, -Eigen::Vector3d::UnitZ()));
    run.max_payload_speed = std::max(run.max_payload_speed, t.payload_velocity.norm());
    add_errors(run.estimator, t, mount, e->quad_position, e->quad_velocity, e->quad_attitude, e->quad_body_rates,
               e->quad_acceleration, e->payload_position, e->payload_velocity, e->payload_acceleration,
               e->cable_direction, e->cable_direction_rate);
    const MocapSample& m = mocap.back();
    const Eigen::Vector3d naive_cable = (m.payload_position - m.quad_position - m.quad_attitude * mount).normalized();
    add_errors(run.naive, t, mount, m.quad_position, naive_quad_v, m.quad_attitude, naive_rates, naive_quad_a,
               m.payload_position, naive_payload_v, naive_payload_a, naive_cable, naive_cable_rate);
  }
  run.counters = estimator.counters();
  return run;
}

const std::vector<test_support::FlightStep>& circle_flight() {
  static const std::vector<test_support::FlightStep> steps = test_support::fly(test_support::FlightSpec{});
  return steps;
}

struct Bounds {
  double quad_position, quad_velocity, attitude_deg, body_rates, quad_acceleration;
  double payload_position, payload_velocity, payload_acceleration;
  double cable_deg, cable_nominal_deg, cable_rate, cable_rate_nominal;
};

void expect_within(const Errors& e, const Bounds& b, const std::string& what) {
  EXPECT_LT(e.quad_position.value(), b.quad_position) << what;
  EXPECT_LT(e.quad_velocity.value(), b.quad_velocity) << what;
  EXPECT_LT(e.attitude_deg.value(), b.attitude_deg) << what;
  EXPECT_LT(e.body_rates.value(), b.body_rates) << what;
  EXPECT_LT(e.quad_acceleration.value(), b.quad_acceleration) << what;
  EXPECT_LT(e.payload_position.value(), b.payload_position) << what;
  EXPECT_LT(e.payload_velocity.value(), b.payload_velocity) << what;
  EXPECT_LT(e.payload_acceleration.value(), b.payload_acceleration) << what;
  EXPECT_LT(e.cable_deg.value(), b.cable_deg) << what;
  EXPECT_LT(e.cable_nominal_deg.value(), b.cable_nominal_deg) << what;
  EXPECT_LT(e.cable_rate.value(), b.cable_rate) << what;
  EXPECT_LT(e.cable_rate_nominal.value(), b.cable_rate_nominal) << what;
}

// The filters are consistent: the mean squared Mahalanobis distance of the accepted
// innovations is the number of degrees of freedom (6 and 3; measured 5.9-6.1 and
// 2.9-3.1; the mean over 1800 samples has a spread of about 0.1).
void expect_consistent(const FlightErrors& run, const std::string& what) {
  EXPECT_NEAR(run.quad_nis.value(), 6.0, 0.6) << what;
  EXPECT_NEAR(run.payload_nis.value(), 3.0, 0.4) << what;
}

void print_counters(const FlightErrors& run) {
  const Counters& c = run.counters;
  std::printf("   swing up to %.1f deg, payload up to %.2f m/s; motion capture: quadrotor %lu accepted %lu rejected, "
              "payload %lu accepted %lu rejected; unhealthy %ld; mean squared Mahalanobis distance quadrotor %.2f (6 dof), "
              "payload %.2f (3 dof)\n",
              run.largest_swing_deg, run.max_payload_speed, static_cast<unsigned long>(c.quad_accepted),
              static_cast<unsigned long>(c.quad_rejected), static_cast<unsigned long>(c.payload_accepted),
              static_cast<unsigned long>(c.payload_rejected), run.unhealthy, run.quad_nis.value(),
              run.payload_nis.value());
}

// RMS bounds: the figures measured on 2026-12-21 (docs/state_estimator.md) times about 1.5.
// The cable against the truth is dominated by the offset of the true mount (~0.94 deg).
constexpr Bounds kCircle15{4e-4, 3e-3, 0.045, 0.010, 0.12, 5e-4, 9e-3, 0.12, 1.4, 0.045, 0.037, 0.009};
constexpr Bounds kCircle20{5e-4, 4e-3, 0.055, 0.010, 0.12, 6e-4, 0.013, 0.19, 1.6, 0.055, 0.07, 0.015};

}  // namespace

TEST(ClosedLoop, EstimateAgainstTheSimulatorsTruth) {
  const auto& steps = circle_flight();
  const StateEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
  const FlightErrors run = evaluate(steps, params);
  std::printf("circle 1.5 m/s, config/sim.yaml (seed 1), RMS of the error norms from %.0f s to %.0f s at 500 Hz:\n",
              kSettle, steps.back().time);
  print("estimator:", run.estimator);
  print("motion capture alone:", run.naive);
  print_counters(run);
  StateEstimatorParams blended = params;
  blended.cable_rate_blend_time = 0.05;
  const FlightErrors with_gyro = evaluate(steps, blended);
  print("cable gyro blend 0.05 s:", with_gyro.estimator);

  // The flight is what it should be: the payload swings.
  EXPECT_GT(run.largest_swing_deg, 20.0);
  EXPECT_GT(run.max_payload_speed, 2.0);
  EXPECT_EQ(run.unhealthy, 0);
  const Counters& c = run.counters;
  EXPECT_LE(c.quad_rejected + c.payload_rejected, (c.quad_accepted + c.payload_accepted) / 500);
  expect_within(run.estimator, kCircle15, "circle 1.5 m/s, seed 1");
  expect_consistent(run, "circle 1.5 m/s, seed 1");
  // Against motion capture alone.
  const Errors &e = run.estimator, &n = run.naive;
  EXPECT_LT(10 * e.quad_velocity.value(), n.quad_velocity.value());
  EXPECT_LT(10 * e.payload_velocity.value(), n.payload_velocity.value());
  EXPECT_LT(100 * e.quad_acceleration.value(), n.quad_acceleration.value());
  EXPECT_LT(100 * e.payload_acceleration.value(), n.payload_acceleration.value());
  EXPECT_LT(10 * e.cable_rate_nominal.value(), n.cable_rate_nominal.value());
  EXPECT_LT(5 * e.cable_nominal_deg.value(), n.cable_nominal_deg.value());
  // With the mount estimated the relative velocity alone (the default, T = 0) gives the
  // nominal-mount cable's rate at least as well as the cable gyro blend (measured 0.0055
  // and 0.0057 1/s; before the mount estimate the blend was the better, 0.0060 and 0.0075).
  EXPECT_EQ(params.cable_rate_blend_time, 0.0);
  EXPECT_LT(e.cable_rate_nominal.value(), 1.05 * with_gyro.estimator.cable_rate_nominal.value());
}

TEST(ClosedLoop, OtherSeedsAndAFasterCircle) {
  for (uint64_t seed : {2u, 3u, 4u}) {
    for (double rate : {1.5, 2.0}) {
      test_support::FlightSpec spec;
      spec.seed = seed;
      spec.rate = rate;
      const FlightErrors run =
          evaluate(test_support::fly(spec), test_support::estimator_params(test_support::nominal_vehicle()));
      const std::string name = "seed " + std::to_string(seed) + ", " + std::to_string(rate).substr(0, 3) + " m/s";
      print(name.c_str(), run.estimator);
      print_counters(run);
      EXPECT_EQ(run.unhealthy, 0) << name;
      const Counters& c = run.counters;
      EXPECT_LE(c.quad_rejected + c.payload_rejected, (c.quad_accepted + c.payload_accepted) / 500) << name;
      expect_within(run.estimator, rate < 1.75 ? kCircle15 : kCircle20, name);
      expect_consistent(run, name);
    }
  }
}

// Tuning aid (not run by default: --gtest_also_run_disabled_tests): the errors over a
// range of the two tuning parameters without a sensor figure behind them.
TEST(ClosedLoop, DISABLED_Sweep) {
  const auto& steps = circle_flight();
  for (double blend : {0.0, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 1.0}) {
    StateEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
    params.cable_rate_blend_time = blend;
    const std::string name = "blend " + std::to_string(blend);
    print(name.c_str(), evaluate(steps, params).estimator);
  }
  for (double q : {0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5}) {
    StateEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
    params.payload_process_noise = q;
    const FlightErrors run = evaluate(steps, params);
    const std::string name = "payload q " + std::to_string(q);
    print(name.c_str(), run.estimator);
    std::printf("   rejected %lu\n", static_cast<unsigned long>(run.counters.payload_rejected));
  }
}

// The true cable mount up to 5 cm off the model's in any direction (the simulator's
// mismatch.mount_offset; the estimator knows only config/vehicle.yaml's): the payload
// filter estimates it (docs/state_estimator.md, "Mount estimate") and uses it for the
// cable IMU's frame. Without the estimate (mount_sigma = 0, the frame of the nominal
// mount) a lateral 5 cm turns ~0.7 m/s^2 of the specific force into a horizontal
// acceleration error and the 2 m/s circle loses 24 payload frames to the gate.
TEST(ClosedLoop, UnknownMountOffsetsUpTo5cm) {
  struct Case {
    const char* name;
    Eigen::Vector3d offset;  // true - nominal, body frame, m
  };
  const Case cases[] = {{"5 cm forward", {0.05, 0, 0}},       {"5 cm back", {-0.05, 0, 0}},
                        {"5 cm left", {0, 0.05, 0}},          {"5 cm down", {0, 0, -0.05}},
                        {"5 cm diagonal", {0.0289, -0.0289, -0.0289}}, {"config/sim.yaml", {0.01, -0.005, -0.03}}};
  constexpr double kMountTolerance = 3e-3;  // m, |estimated - true| from kSettle on (measured at most 1.2 mm)
  const StateEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
  for (const Case& c : cases) {
    for (double rate : {1.5, 2.0}) {
      test_support::FlightSpec spec;
      spec.mount_offset = c.offset;
      spec.rate = rate;
      const std::vector<test_support::FlightStep> steps = test_support::fly(spec);
      const std::string name = std::string(c.name) + ", " + std::to_string(rate).substr(0, 3) + " m/s";
      // The mount estimate along the flight.
      StateEstimator estimator(params);
      const Eigen::Vector3d truth = params.cable_mount + c.offset;
      double worst_after_settle = 0, within_from = -1;
      for (const test_support::FlightStep& step : steps) {
        test_support::feed(estimator, step);
        const std::optional<VehicleStateEstimate> e = estimator.latest();
        if (!step.imu || !e) continue;
        const double error = (e->cable_mount - truth).norm();
        if (step.time >= kSettle) worst_after_settle = std::max(worst_after_settle, error);
        if (error > kMountTolerance) within_from = -1;
        else if (within_from < 0) within_from = step.time;
      }
      const Eigen::Vector3d final_error = estimator.latest()->cable_mount - truth;
      const FlightErrors run = evaluate(steps, params);
      print(name.c_str(), run.estimator);
      print_counters(run);
      std::printf("   mount estimate within %.0f mm of the truth from %.2f s on; largest error from %.0f s %.2f mm, "
                  "final (%.2f, %.2f, %.2f) mm\n", 1e3 * kMountTolerance, within_from, kSettle,
                  1e3 * worst_after_settle, 1e3 * final_error.x(), 1e3 * final_error.y(), 1e3 * final_error.z());
      EXPECT_LT(worst_after_settle, kMountTolerance) << name;
      EXPECT_GE(within_from, 0.0) << name;
      EXPECT_LT(within_from, kSettle) << name;
      // No frame lost to the mount. Seed 1 has one quadrotor frame (11.351 s, squared
      // distance 33 > 27.86) and, on the 2 m/s circle, one payload frame (5.176 s, 21.2 >
      // 21.11) beyond the gate at every mount, the nominal one included: the gate's 1e-4
      // false alarms, not the offset.
      const Counters& n = run.counters;
      EXPECT_LE(n.quad_rejected, 1u) << name;
      EXPECT_LE(n.payload_rejected, rate < 1.75 ? 0u : 1u) << name;
      EXPECT_EQ(run.unhealthy, 0) << name;
      expect_consistent(run, name);
      // The accuracy of the nominal mount's flights (the cable against the true cable
      // includes the offset itself, up to 4.3 deg: not bounded here).
      Bounds bounds = rate < 1.75 ? kCircle15 : kCircle20;
      bounds.cable_deg = 90;
      bounds.cable_rate = rate < 1.75 ? 0.08 : 0.2;  // the true cable's rate, dominated by the offset
      expect_within(run.estimator, bounds, name);
    }
  }
  // Without the estimate: the 2 m/s circle with the mount 5 cm forward.
  test_support::FlightSpec spec;
  spec.mount_offset = Eigen::Vector3d(0.05, 0, 0);
  spec.rate = 2.0;
  StateEstimatorParams nominal_frame = params;
  nominal_frame.mount_sigma = 0;
  const FlightErrors without = evaluate(test_support::fly(spec), nominal_frame);
  print("nominal mount's frame:", without.estimator);
  print_counters(without);
  EXPECT_GT(without.counters.payload_rejected, 10u);
}

// Seeds 2 to 4 with the mount 5 cm forward, both circles: not one frame rejected.
TEST(ClosedLoop, MountForwardOtherSeedsRejectNothing) {
  const StateEstimatorParams params = test_support::estimator_params(test_support::nominal_vehicle());
  for (uint64_t seed : {2u, 3u, 4u}) {
    for (double rate : {1.5, 2.0}) {
      test_support::FlightSpec spec;
      spec.seed = seed;
      spec.rate = rate;
      spec.mount_offset = Eigen::Vector3d(0.05, 0, 0);
      const FlightErrors run = evaluate(test_support::fly(spec), params);
      const std::string name = "mount 5 cm forward, seed " + std::to_string(seed) + ", " +
                               std::to_string(rate).substr(0, 3) + " m/s";
      std::printf("%s: ", name.c_str());
      print_counters(run);
      EXPECT_EQ(run.counters.quad_rejected + run.counters.payload_rejected, 0u) << name;
      EXPECT_EQ(run.unhealthy, 0) << name;
    }
  }
}
