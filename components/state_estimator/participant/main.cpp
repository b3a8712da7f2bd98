// autotrans-state-estimator: the state estimator on the bus (glue only; the filters
// are autotrans_state_estimator, docs/state_estimator.md).
//
// Reads every sample of <vehicle>/imu, <vehicle>/cable_imu and <vehicle>/mocap (a
// SampleQueue each: in lockstep exactly those a clock named, so a run repeats) and,
// every 1/rate_hz seconds of the node's clock, feeds them to the estimator in stamp
// order and publishes <vehicle>/state at the newest IMU sample. It publishes only
// while the estimate is healthy (both filters started, every stream fresher than its
// timeout, a cable direction worth the name): with a stale or missing stream it
// says so in its heartbeat (PARTICIPANT_DEGRADED, naming the stream) and in its log,
// with the node's time, and stops publishing rather than extrapolate. Rejected
// motion-capture outliers are counted in the heartbeat and printed at exit
// (tests/conformance/state_estimator_streams.sh).
//
//   autotrans-state-estimator [--config FILE] [--set key=value ...] [runtime flags]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "autotrans/runtime/message_helpers.hpp"
#include "autotrans/runtime/node.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/runtime/sample_queue.hpp"
#include "autotrans/state_estimator/state_estimator.hpp"
#include "autotrans/vehicle/vehicle.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

constexpr double kPi = 3.14159265358979323846;

runtime::ParamSchema state_estimator_schema() {
  const state_estimator::StateEstimatorParams d;
  runtime::ParamSchema s;
  s.number("rate_hz", 500, 10, 10000, "update and publish rate, Hz (the quadrotor IMU's)");
  for (const auto& [name, imu] : {std::pair<const char*, const state_estimator::ImuNoiseDensities&>{"imu", d.imu},
                                  {"cable_imu", d.cable_imu}}) {
    const std::string k = std::string(name) + ".";
    s.number(k + "gyro_noise_density", imu.gyro_noise_density, 0, 1, "rad/s/sqrt(Hz)");
    s.number(k + "gyro_bias_walk", imu.gyro_bias_walk, 0, 1, "rad/s^2/sqrt(Hz)");
    s.number(k + "accel_noise_density", imu.accel_noise_density, 0, 10, "m/s^2/sqrt(Hz)");
    s.number(k + "accel_bias_walk", imu.accel_bias_walk, 0, 10, "m/s^3/sqrt(Hz)");
  }
  s.number("imu_rate_hz", d.imu_rate_hz, 1, 10000, "nominal quadrotor IMU rate, Hz (sizes the history)");
  s.number("cable_imu_rate_hz", d.cable_imu_rate_hz, 1, 10000, "nominal cable IMU rate, Hz (sizes the history)");
  s.number("mocap.position_sigma", d.mocap_position_sigma, 1e-6, 1, "m per axis");
  s.number("mocap.attitude_sigma_deg", d.mocap_attitude_sigma * 180 / kPi, 1e-4, 45, "degrees per axis");
  s.number("gate.quad", d.quad_gate, 1, 1e6, "squared Mahalanobis distance of the quadrotor pose (6 dof)");
  s.number("gate.payload", d.payload_gate, 1, 1e6, "squared Mahalanobis distance of the payload position (3 dof)");
  s.number("history_s", d.history_length, 0.005, 2, "how late a motion-capture sample may be, s");
  s.number("timeout.mocap_s", d.mocap_timeout, 0.005, 10, "healthy only while motion capture is younger, s");
  s.number("timeout.imu_s", d.imu_timeout, 0.001, 1, "healthy only while the quadrotor IMU is younger, s");
  s.number("timeout.cable_imu_s", d.cable_imu_timeout, 0.001, 1, "healthy only while the cable IMU is younger, s");
  s.number("cable_rate_blend_time_s", d.cable_rate_blend_time, 0, 10, "cable gyro blend time constant, s (0: off)");
  s.number("payload_process_noise", d.payload_process_noise, 0, 100, "m/s^2/sqrt(Hz)");
  s.number("mount_estimation.initial_sigma", d.mount_sigma, 0, 0.3,
           "prior sigma of the true cable mount around config/vehicle.yaml's, m per axis (0: not estimated)");
  s.number("mount_estimation.cable_length_sigma", d.cable_length_sigma, 0, 0.1,
           "noise of the taut-cable length pseudo-measurement, m (0: not applied)");
  s.number("mount_estimation.taut_specific_force", d.taut_specific_force, 0, 100,
           "taut while the cable accelerometer's specific force up the cable exceeds this, m/s^2");
  s.number("mount_estimation.settle_sigma", d.payload_settle_sigma, 1e-3, 100,
           "published only once the payload acceleration's standard deviation is at most this, m/s^2");
  return s;
}

state_estimator::StateEstimatorParams estimator_params(const runtime::Params& params, const vehicle::Vehicle& vehicle) {
  state_estimator::StateEstimatorParams p;
  auto imu = [&](const std::string& name) {
    return state_estimator::ImuNoiseDensities{
        params.number(name + ".gyro_noise_density"), params.number(name + ".gyro_bias_walk"),
        params.number(name + ".accel_noise_density"), params.number(name + ".accel_bias_walk")};
  };
  p.imu = imu("imu");
  p.cable_imu = imu("cable_imu");
  p.imu_rate_hz = params.number("imu_rate_hz");
  p.cable_imu_rate_hz = params.number("cable_imu_rate_hz");
  p.mocap_position_sigma = params.number("mocap.position_sigma");
  p.mocap_attitude_sigma = params.number("mocap.attitude_sigma_deg") * kPi / 180;
  p.quad_gate = params.number("gate.quad");
  p.payload_gate = params.number("gate.payload");
  p.history_length = params.number("history_s");
  p.mocap_timeout = params.number("timeout.mocap_s");
  p.imu_timeout = params.number("timeout.imu_s");
  p.cable_imu_timeout = params.number("timeout.cable_imu_s");
  p.cable_rate_blend_time = params.number("cable_rate_blend_time_s");
  p.payload_process_noise = params.number("payload_process_noise");
  p.mount_sigma = params.number("mount_estimation.initial_sigma");
  p.cable_length_sigma = params.number("mount_estimation.cable_length_sigma");
  p.taut_specific_force = params.number("mount_estimation.taut_specific_force");
  p.payload_settle_sigma = params.number("mount_estimation.settle_sigma");
  p.cable_mount = vehicle.cable_mount;
  p.cable_length = vehicle.cable_length;
  p.gravity = vehicle.gravity;
  try {
    p.validate();
  } catch (const std::invalid_argument& error) {
    // Name the configuration key of the field (the message names the field).
    const std::string what = error.what();
    std::string key = "state estimator parameters";
    for (const auto& [field, name] : {std::pair<const char*, const char*>{"mount_sigma", "mount_estimation.initial_sigma"},
                                      {"cable_length_sigma", "mount_estimation.cable_length_sigma"},
                                      {"taut_specific_force", "mount_estimation.taut_specific_force"},
                                      {"payload_settle_sigma", "mount_estimation.settle_sigma"}})
      if (what.find(std::string("StateEstimatorParams.") + field + ":") != std::string::npos) key = name;
    throw ConfigError("", 0, key, what);
  }
  return p;
}

Eigen::Vector3d eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
double seconds(int64_t ns) { return 1e-9 * static_cast<double>(ns); }

state_estimator::ImuSample imu_of(const msg::ImuSample& m) {
  return {seconds(m.header().stamp_ns()), eigen(m.angular_velocity()), eigen(m.linear_acceleration())};
}

msg::VehicleState to_msg(const state_estimator::VehicleStateEstimate& e) {
  auto v = [](const Eigen::Vector3d& x) { return runtime::vector3(x.x(), x.y(), x.z()); };
  msg::VehicleState m;
  m.header().stamp_ns(static_cast<int64_t>(std::llround(e.stamp * 1e9)));
  m.header().frame_id("world");
  m.quad_position(v(e.quad_position));
  m.quad_velocity(v(e.quad_velocity));
  const Eigen::Quaterniond& q = e.quad_attitude;
  m.quad_attitude(runtime::quaternion(q.w(), q.x(), q.y(), q.z()));
  m.quad_body_rates(v(e.quad_body_rates));
  m.quad_acceleration(v(e.quad_acceleration));
  m.payload_position(v(e.payload_position));
  m.payload_velocity(v(e.payload_velocity));
  m.payload_acceleration(v(e.payload_acceleration));
  m.cable_direction(v(e.cable_direction));
  m.cable_direction_rate(v(e.cable_direction_rate));
  return m;
}

// What a heartbeat says about an unhealthy estimate.
std::string unhealthy_reason(const state_estimator::Health& h) {
  if (!h.initialised) return "waiting for motion capture and both IMUs";
  std::string stale;
  auto add = [&](bool fresh, const char* what) {
    if (!fresh) stale += std::string(stale.empty() ? "" : ", ") + what;
  };
  add(h.imu_fresh, "imu");
  add(h.cable_imu_fresh, "cable_imu");
  add(h.quad_mocap_fresh, "mocap (quadrotor)");
  add(h.payload_mocap_fresh, "mocap (payload)");
  if (!stale.empty()) return "stale: " + stale + "; state not published";
  if (!h.payload_settled)
    return "payload filter settling (its acceleration not yet known to mount_estimation.settle_sigma); "
           "state not published";
  return "cable shorter than half its length (slack or a bad marker); state not published";
}

int run(std::vector<std::string> args) {
  runtime::Params params = runtime::load_participant_params(
      state_estimator_schema(), runtime::config_dir() + "/state_estimator.yaml", args);
  auto node_options = runtime::node_options_from_args("state_estimator", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  state_estimator::StateEstimator estimator(estimator_params(params, vehicle));
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / params.number("rate_hz")));

  runtime::Node node(node_options);
  // A second of samples at the nominal rates at most; older ones are dropped and counted.
  runtime::SampleQueue<msg::ImuSample> imu(node, node.ns("imu"), QosProfile::Sensor, 1000);
  runtime::SampleQueue<msg::ImuSample> cable_imu(node, node.ns("cable_imu"), QosProfile::Sensor, 500);
  runtime::SampleQueue<msg::MotionCapture> mocap(node, node.ns("mocap"), QosProfile::Sensor, 400);
  auto state_pub = node.publisher<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);

  uint64_t published = 0, withheld = 0, out_of_order = 0;
  std::string last_reason;
  std::optional<double> withheld_since;  // node clock, s: since when no state is published
  node.every(period, [&] {
    // Both IMUs in stamp order (ties: the quadrotor's first), then motion capture,
    // which the estimator places in its history by stamp.
    std::vector<state_estimator::ImuSample> quad_samples, cable_samples;
    for (const auto& m : imu.take()) quad_samples.push_back(imu_of(m));
    for (const auto& m : cable_imu.take()) cable_samples.push_back(imu_of(m));
    auto by_stamp = [](const auto& a, const auto& b) { return a.stamp < b.stamp; };
    std::stable_sort(quad_samples.begin(), quad_samples.end(), by_stamp);
    std::stable_sort(cable_samples.begin(), cable_samples.end(), by_stamp);
    size_t i = 0, j = 0;
    while (i < quad_samples.size() || j < cable_samples.size()) {
      const bool quad_next = j == cable_samples.size() ||
                             (i < quad_samples.size() && quad_samples[i].stamp <= cable_samples[j].stamp);
      const bool in_order = quad_next ? estimator.add_imu(quad_samples[i++]) : estimator.add_cable_imu(cable_samples[j++]);
      if (!in_order) ++out_of_order;
    }
    std::vector<msg::MotionCapture> frames = mocap.take();
    std::stable_sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) {
      return a.header().stamp_ns() < b.header().stamp_ns();
    });
    for (const auto& m : frames) {
      const auto& q = m.quad_attitude();
      estimator.add_mocap({seconds(m.header().stamp_ns()), eigen(m.quad_position()),
                           Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized(), eigen(m.payload_position())});
    }
    const double now = seconds(node.now_ns());
    const state_estimator::Health health = estimator.health(now);
    const auto estimate = estimator.latest();
    const state_estimator::Counters& c = estimator.counters();
    if (!health.ok() || !estimate) {
      if (!withheld_since) withheld_since = now;
      ++withheld;
      const std::string reason = unhealthy_reason(health);
      if (reason != last_reason) {
        node.set_state(published ? msg::PARTICIPANT_DEGRADED : msg::PARTICIPANT_STARTING, reason);
        // With the node's time: in simulation that is what places it in a flight's log.
        if (published) spdlog::warn("t = {:.3f} s: {}", now, reason);
        last_reason = reason;
      }
      return;
    }
    if (published && withheld_since)
      spdlog::info("t = {:.3f} s: healthy again, state published (withheld for {:.3f} s)", now, now - *withheld_since);
    withheld_since.reset();
    msg::VehicleState out = to_msg(*estimate);
    if (state_pub->publish(out)) ++published;
    const std::string running = fmt::format(
        "estimating: {} motion-capture outliers rejected (quadrotor {}, payload {}), {} re-initialisations",
        c.quad_rejected + c.payload_rejected, c.quad_rejected, c.payload_rejected, c.reinitialisations);
    if (running != last_reason) {
      node.set_state(msg::PARTICIPANT_RUNNING, running);
      last_reason = running;
    }
  });
  node.set_state(msg::PARTICIPANT_STARTING, "waiting for motion capture and both IMUs");
  node.spin();
  const state_estimator::Counters& c = estimator.counters();
  if (const auto e = estimator.latest()) {
    const Eigen::Vector3d offset = e->cable_mount - vehicle.cable_mount;
    std::printf("state estimator: cable mount estimated at (%.1f, %.1f, %.1f) mm from the nominal one (body frame), "
                "%llu taut-cable length updates\n",
                1e3 * offset.x(), 1e3 * offset.y(), 1e3 * offset.z(),
                static_cast<unsigned long long>(c.cable_length_updates));
  }
  std::printf("state estimator: %llu states published, %llu withheld (unhealthy), %llu imu, %llu cable imu, "
              "%llu mocap, %llu outliers rejected (quadrotor %llu, payload %llu), %llu re-initialisations, "
              "%llu out of order, %llu samples rejected\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(withheld),
              static_cast<unsigned long long>(c.imu), static_cast<unsigned long long>(c.cable_imu),
              static_cast<unsigned long long>(c.mocap),
              static_cast<unsigned long long>(c.quad_rejected + c.payload_rejected),
              static_cast<unsigned long long>(c.quad_rejected), static_cast<unsigned long long>(c.payload_rejected),
              static_cast<unsigned long long>(c.reinitialisations),
              static_cast<unsigned long long>(out_of_order),
              static_cast<unsigned long long>(node.counters().rejected.load()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return runtime::participant_main("autotrans-state-estimator", argc, argv, run);
}
