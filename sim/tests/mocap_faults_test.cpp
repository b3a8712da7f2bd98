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
