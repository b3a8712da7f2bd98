// Sensor and disturbance statistics match their configured densities.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "autotrans/sim/simulator.hpp"

using namespace autotrans::sim;
namespace vehicle = autotrans::vehicle;
using autotrans::runtime::ConfigError;
using autotrans::runtime::Params;

namespace {

double standard_deviation(const std::vector<double>& values) {
  double mean = 0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double variance = 0;
  for (double v : values) variance += (v - mean) * (v - mean);
  return std::sqrt(variance / static_cast<double>(values.size() - 1));
}

vehicle::Vehicle nominal() {
  return vehicle::load_vehicle_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/vehicle.yaml");
}

Params sim_params() {
  Params params(sim_schema());
  params.load_file(std::string(AUTOTRANS_SOURCE_DIR) + "/config/sim.yaml");
  return params;
}

}  // namespace

TEST(Sensors, ImuWhiteNoiseMatchesDensity) {
  ImuNoise noise{400, 1.7e-4, 0, 2.0e-3, 0};
  ImuModel imu(noise, 7);
  std::vector<double> gyro, accel;
  for (int i = 0; i < 40000; ++i) {
    const ImuReading r = imu.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 9.81));
    gyro.push_back(r.angular_velocity.x());
    accel.push_back(r.linear_acceleration.z());
  }
  // sigma = N sqrt(f); 40000 samples give the estimate to about 0.4 %.
  EXPECT_NEAR(standard_deviation(gyro) / (1.7e-4 * std::sqrt(400.0)), 1.0, 0.02);
  EXPECT_NEAR(standard_deviation(accel) / (2.0e-3 * std::sqrt(400.0)), 1.0, 0.02);
}

TEST(Sensors, ImuBiasRandomWalkMatchesDensity) {
  // Over T seconds a random walk of density B spreads to B sqrt(T): check across seeds.
  const double walk = 3e-3, rate = 500, seconds = 4;
  std::vector<double> final_bias;
  for (uint64_t seed = 0; seed < 400; ++seed) {
    ImuModel imu(ImuNoise{rate, 0, 0, 0, walk}, seed);
    for (int i = 0; i < static_cast<int>(rate * seconds); ++i) imu.sample(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    final_bias.push_back(imu.accel_bias().y());
  }
  EXPECT_NEAR(standard_deviation(final_bias) / (walk * std::sqrt(seconds)), 1.0, 0.12);
}

TEST(Disturbances, GustsHaveConfiguredSigmaAndCorrelationTime) {
  WindParams params;
  params.mean = {4.5, 0, 0};
  params.gust_sigma = 1.2;
  params.gust_length = 9.0;  // correlation time L / V = 2 s
  Wind wind(params, 11);
  const double dt = 0.01;
  std::vector<double> x;
  for (int i = 0; i < 400000; ++i) x.push_back(wind.step(dt).x() - 4.5);
  EXPECT_NEAR(standard_deviation(x) / 1.2, 1.0, 0.05);
  // Autocorrelation at one correlation time is exp(-1).
  const size_t lag = 200;
  double sum = 0, norm = 0;
  for (size_t i = 0; i + lag < x.size(); ++i) sum += x[i] * x[i + lag];
  for (double v : x) norm += v * v;
  EXPECT_NEAR(sum / norm, std::exp(-1.0), 0.05);
}

TEST(Simulator, MocapLatencyAndRotorTelemetryNoise) {
  Params params = sim_params();
  params.set_from_string("mocap.latency_s=0.004", "test");
  params.set_from_string("mocap.rate_hz=1000", "test");
  params.set_from_string("rotor_telemetry.noise_rpm=30", "test");
  params.set_from_string("rotor_telemetry.rate_hz=1000", "test");
  Simulator sim(nominal(), sim_from(params));
  sim.reset({0, 0, 1}, 0);
  std::vector<double> rotor_error;
  for (int k = 0; k < 3000; ++k) {
    const double t = sim.time();
    const Eigen::Vector4d true_speeds = sim.physics().state().rotor_speeds;
    const StepOutput out = sim.step();
    ASSERT_TRUE(out.mocap);
    // What is reported at t describes t - latency.
    EXPECT_NEAR(out.mocap->stamp, std::max(0.0, t - 0.004), 1e-12);
    ASSERT_TRUE(out.rotor_speeds);
    if (k > 10) rotor_error.push_back((*out.rotor_speeds)(0) - true_speeds(0));
  }
  // Hover: speeds constant, so the 2 ms delay does not matter; the noise does.
  EXPECT_NEAR(standard_deviation(rotor_error) / (30 * vehicle::kRpmToRadPerSecond), 1.0, 0.06);
}

TEST(Simulator, HoverWithDisturbancesOffStaysWithinOneCentimetre) {
  Params params = sim_params();
  for (const char* off : {"mismatch.mount_offset_x=0", "mismatch.mount_offset_y=0", "mismatch.mount_offset_z=0",
                          "aero.rotor_drag_x=0", "aero.rotor_drag_y=0"})
    params.set_from_string(off, "test");
  Simulator sim(nominal(), sim_from(params));
  sim.reset({1, 2, 1.5}, 0.4);
  const Eigen::Vector3d start = sim.physics().state().payload_position;
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    worst = std::max(worst, (sim.physics().state().payload_position - start).norm());
  }
  EXPECT_LT(worst, 0.01);
}

TEST(Simulator, AddedMassIsHookedOnAtItsTime) {
  Params params = sim_params();
  params.set_from_string("added_mass=0.2", "test");
  params.set_from_string("added_mass_time=0.5", "test");
  Simulator sim(nominal(), sim_from(params));
  sim.reset({0, 0, 1}, 0);
  while (sim.time() < 0.499) sim.step();
  EXPECT_NEAR(sim.physics().vehicle().payload_mass, 0.283, 1e-12);
  sim.step();
  sim.step();
  EXPECT_NEAR(sim.physics().vehicle().payload_mass, 0.483, 1e-12);
  // The hover thrust no longer carries it: the system sinks.
  for (int k = 0; k < 500; ++k) sim.step();
  EXPECT_LT(sim.physics().state().payload_velocity.z(), -0.3);
}

TEST(Simulator, BadParametersNameTheKey) {
  auto key_of = [](const char* assignment) {
    Params params = sim_params();
    params.set_from_string(assignment, "test");
    try {
      Simulator sim(nominal(), sim_from(params));
    } catch (const ConfigError& error) {
      return error.key();
    }
    return std::string();
  };
  EXPECT_EQ(key_of("imu.rate_hz=300"), "imu.rate_hz");  // does not divide 1000 Hz
  EXPECT_EQ(key_of("wind.gust_sigma=-1"), "wind.gust_sigma");
  EXPECT_EQ(key_of("mismatch.thrust_coefficient_scale=0"), "mismatch.thrust_coefficient_scale");
  EXPECT_EQ(key_of("added_mass=-0.3"), "added_mass");
}
