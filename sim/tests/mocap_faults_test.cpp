// Motion-capture faults (config/sim.yaml `faults.*`): a run with them is the run of the
// same seed without them, except in exactly the frames the fault names.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "autotrans/sim/simulator.hpp"

using namespace autotrans::sim;
namespace vehicle = autotrans::vehicle;
using autotrans::runtime::ConfigError;
using autotrans::runtime::Params;

namespace {

Params sim_params() {
  Params params(sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return params;
}

// The frames output in `seconds` of hover, by the step that output them.
std::map<uint64_t, MocapReading> frames(const std::vector<std::string>& assignments, double seconds) {
  Params params = sim_params();
  for (const auto& a : assignments) params.set_from_string(a, "test");
  Simulator sim(vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml"),
                sim_from(params));
  sim.reset({0, 0, 1}, 0);
  std::map<uint64_t, MocapReading> out;
  while (sim.time() < seconds - 1e-9) {
    const uint64_t step = sim.steps();
    const StepOutput o = sim.step();
    if (o.mocap) out.emplace(step, *o.mocap);
  }
  return out;
}

bool same(const MocapReading& a, const MocapReading& b) {
  return a.stamp == b.stamp && a.quad_position == b.quad_position && a.payload_position == b.payload_position &&
         a.quad_attitude.coeffs() == b.quad_attitude.coeffs();
}

}  // namespace

TEST(MocapFaults, DropoutRemovesExactlyTheFramesOutputInItsInterval) {
  // 200 Hz frames on a 1 ms step: output at every 5th step, stamped 4 ms earlier.
  const auto clean = frames({}, 1.5);
  ASSERT_EQ(clean.size(), 300u);
  struct Case {
    double start, duration;
    uint64_t first_step, last_step, removed;  // the output steps removed, inclusive
  };
  // On the frame grid: [0.3, 0.8) holds the frames output at 0.300 .. 0.795 s. Off the
  // grid: [0.3012, 0.3988) holds 0.305 .. 0.395 s.
  for (const Case c : {Case{0.3, 0.5, 300, 795, 100}, Case{0.3012, 0.0976, 305, 395, 19}}) {
    const auto faulted = frames({"faults.mocap_dropout_start_s=" + std::to_string(c.start),
                                 "faults.mocap_dropout_duration_s=" + std::to_string(c.duration)},
                                1.5);
    EXPECT_EQ(clean.size() - faulted.size(), c.removed) << c.start;
    for (const auto& [step, frame] : clean) {
      const bool inside = step >= c.first_step && step <= c.last_step;
      const auto it = faulted.find(step);
      EXPECT_EQ(it == faulted.end(), inside) << "step " << step;
      // The frames kept are those of the clean run, bit for bit (the noise drawn is the same).
      if (it != faulted.end()) {
        EXPECT_TRUE(same(it->second, frame)) << "step " << step;
      }
    }
    // The last frame before and the first after, with their stamps (latency 4 ms).
    EXPECT_EQ(faulted.lower_bound(c.first_step)->first, c.last_step + 5);
    EXPECT_NEAR(faulted.at(c.first_step - 5).stamp, 1e-3 * static_cast<double>(c.first_step - 5) - 0.004, 1e-12);
    EXPECT_NEAR(faulted.at(c.last_step + 5).stamp, 1e-3 * static_cast<double>(c.last_step + 5) - 0.004, 1e-12);
  }
}

TEST(MocapFaults, OutlierMovesOneFrameByExactlyTheJump) {
  const auto clean = frames({}, 1.0);
  // 0.4012 s lies between frames: the first one output at or after it is that of 0.405 s.
  const auto faulted = frames({"faults.mocap_outlier_time_s=0.4012", "faults.mocap_outlier_jump_x=0.1",
                               "faults.mocap_outlier_jump_y=0.3", "faults.mocap_outlier_jump_z=-0.05"},
                              1.0);
  ASSERT_EQ(faulted.size(), clean.size());
  int differing = 0;
  for (const auto& [step, frame] : clean) {
    const MocapReading& f = faulted.at(step);
    if (same(f, frame)) continue;
    ++differing;
    EXPECT_EQ(step, 405u);
    EXPECT_NEAR((f.quad_position - frame.quad_position - Eigen::Vector3d(0.1, 0.3, -0.05)).norm(), 0, 1e-12);
    EXPECT_EQ(f.stamp, frame.stamp);
    EXPECT_EQ(f.payload_position, frame.payload_position);
    EXPECT_EQ(f.quad_attitude.coeffs(), frame.quad_attitude.coeffs());
  }
  EXPECT_EQ(differing, 1);
  EXPECT_TRUE(same(faulted.at(410), clean.at(410)));  // the next frame is clean
}

TEST(MocapFaults, AnOutlierDuringADropoutLandsOnTheFirstFrameAfterIt) {
  const auto clean = frames({}, 1.0);
  const auto faulted = frames({"faults.mocap_dropout_start_s=0.3", "faults.mocap_dropout_duration_s=0.2",
                               "faults.mocap_outlier_time_s=0.35", "faults.mocap_outlier_jump_z=0.3"},
                              1.0);
  EXPECT_EQ(clean.size() - faulted.size(), 40u);
  EXPECT_FALSE(faulted.count(495));
  EXPECT_NEAR(faulted.at(500).quad_position.z() - clean.at(500).quad_position.z(), 0.3, 1e-12);
  EXPECT_TRUE(same(faulted.at(505), clean.at(505)));
}

TEST(MocapFaults, BadValuesNameTheKey) {
  auto key_of = [](const std::string& assignment) {
    Params params = sim_params();
    params.set_from_string(assignment, "test");
    try {
      sim_from(params);
    } catch (const ConfigError& error) {
      return error.key();
    }
    return std::string();
  };
  EXPECT_EQ(key_of("faults.mocap_dropout_start_s=-1"), "faults.mocap_dropout_start_s");
  EXPECT_EQ(key_of("faults.mocap_dropout_duration_s=-0.1"), "faults.mocap_dropout_duration_s");
  EXPECT_EQ(key_of("faults.mocap_outlier_time_s=-2"), "faults.mocap_outlier_time_s");
  EXPECT_EQ(key_of("faults.mocap_outlier_jump_y=300"), "faults.mocap_outlier_jump_y");
  EXPECT_EQ(key_of("faults.mocap_outlier_jump_z=0.3"), "");  // a valid one
  // A non-number is refused when it is set, naming the key too.
  Params params = sim_params();
  try {
    params.set_from_string("faults.mocap_outlier_jump_x=nan", "test");
    ADD_FAILURE() << "nan accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.key(), "faults.mocap_outlier_jump_x");
  }
}

// The quadrotor IMU's and the rotor telemetry's dropouts remove exactly their samples in
// [start, start + duration) and nothing else: the other streams, and the samples before
// and after, are those of the clean run of the same seed.
TEST(SensorFaults, ImuAndRotorSpeedDropoutsRemoveExactlyTheirSamples) {
  struct Counts {
    std::map<uint64_t, Eigen::Vector3d> gyro;
    std::map<uint64_t, Eigen::Vector4d> speeds;
    size_t mocap = 0, cable = 0;
  };
  auto run = [](const std::vector<std::string>& assignments) {
    Params params = sim_params();
    for (const auto& a : assignments) params.set_from_string(a, "test");
    Simulator sim(vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml"),
                  sim_from(params));
    sim.reset({0, 0, 1}, 0);
    Counts c;
    while (sim.time() < 1.0 - 1e-9) {
      const uint64_t step = sim.steps();
      const StepOutput o = sim.step();
      if (o.imu) c.gyro.emplace(step, o.imu->angular_velocity);
      if (o.rotor_speeds) c.speeds.emplace(step, *o.rotor_speeds);
      c.mocap += o.mocap.has_value();
      c.cable += o.cable_imu.has_value();
    }
    return c;
  };
  const Counts clean = run({});
  // 500 Hz on a 1 ms step: a sample every 2nd step; [0.3, 0.5) holds 100 of each.
  const Counts faulted = run({"faults.imu_dropout_start_s=0.3", "faults.imu_dropout_duration_s=0.2",
                              "faults.rotor_speeds_dropout_start_s=0.3", "faults.rotor_speeds_dropout_duration_s=0.2"});
  EXPECT_EQ(clean.gyro.size(), 500u);
  EXPECT_EQ(clean.gyro.size() - faulted.gyro.size(), 100u);
  EXPECT_EQ(clean.speeds.size() - faulted.speeds.size(), 100u);
  EXPECT_EQ(faulted.gyro.count(298), 1u);
  EXPECT_EQ(faulted.gyro.count(300), 0u);
  EXPECT_EQ(faulted.gyro.count(498), 0u);
  EXPECT_EQ(faulted.gyro.count(500), 1u);
  for (const auto& [step, gyro] : faulted.gyro) EXPECT_EQ(gyro, clean.gyro.at(step)) << step;
  for (const auto& [step, speeds] : faulted.speeds) EXPECT_EQ(speeds, clean.speeds.at(step)) << step;
  EXPECT_EQ(faulted.mocap, clean.mocap);
  EXPECT_EQ(faulted.cable, clean.cable);
}

// A push on the payload (faults.push_*) adds exactly its impulse to the whole vehicle's
// momentum over its window, whatever the cable passes on inside (equal and opposite):
// F T = 0.1 N s here; only the drag of the slightly different velocities differs.
TEST(SensorFaults, APushAddsItsImpulseToTheVehiclesMomentum) {
  auto momentum_at = [](const std::vector<std::string>& assignments, double until) {
    Params params = sim_params();
    for (const auto& a : assignments) params.set_from_string(a, "test");
    Simulator sim(vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml"),
                  sim_from(params));
    sim.reset({0, 0, 1}, 0);
    const double hover = std::sqrt((sim.true_vehicle().quad_mass + sim.true_vehicle().payload_mass) *
                                   sim.true_vehicle().gravity / (4 * sim.true_vehicle().rotor.thrust_coefficient));
    sim.set_rotor_command(Eigen::Vector4d::Constant(hover));
    while (sim.time() < until - 1e-9) sim.step();
    const auto& s = sim.physics().state();
    return Eigen::Vector3d(sim.true_vehicle().quad_mass * s.quad_velocity + sim.true_vehicle().payload_mass * s.payload_velocity);
  };
  const std::vector<std::string> push{"faults.push_start_s=0.2", "faults.push_duration_s=0.1", "faults.push_force_x=1.0"};
  EXPECT_EQ(momentum_at(push, 0.2), momentum_at({}, 0.2));  // nothing before the window
  const Eigen::Vector3d added = momentum_at(push, 0.3) - momentum_at({}, 0.3);
  EXPECT_NEAR(added.x(), 0.1, 0.005) << added.transpose();
  EXPECT_NEAR(added.y(), 0.0, 1e-3);
  EXPECT_NEAR(added.z(), 0.0, 1e-3);
}
