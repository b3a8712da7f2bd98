// autotrans-estimator: the external-force estimator on the bus (glue only; the
// estimator is autotrans_estimator).
//
// Reads <vehicle>/state (attitude, cable direction, measured accelerations),
// <vehicle>/rotor_speeds and, with quad_acceleration_source: imu, <vehicle>/imu
// (a_Q = R f_imu - g e_z, the IMU at the centre of mass); publishes
// <vehicle>/external_forces every 1/rate_hz seconds of the node's clock. An
// estimate with a non-finite component is counted and not published, and the
// estimator is reset.
//
//   autotrans-estimator [--config FILE] [--set key=value ...] [runtime flags]
#include <cmath>
#include <cstdio>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/vehicle/vehicle.hpp"
#include "autotrans/estimator/external_force_estimator.hpp"
#include "autotrans/runtime/message_helpers.hpp"
#include "autotrans/runtime/node.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

runtime::ParamSchema estimator_schema() {
  const estimator::ForceWindowParams w;
  const optim::LbfgsParams solver = estimator::ExternalForceEstimatorParams::default_solver();
  runtime::ParamSchema s;
  s.number("rate_hz", 100, 1, 1000, "update and publish rate, Hz (also the input filters' sample rate)");
  s.integer("window.size", w.size, 1, 1000, "samples in the sliding window");
  s.number("window.huber_threshold", w.huber_threshold, 1e-6, 1e3, "d, N");
  s.number("window.regularization", w.regularization, 0, 1e6, "k_r");
  s.number("window.regularization_threshold", w.regularization_threshold, 1e-6, 1e3, "d_r, N");
  s.number("filter.cutoff_hz", 10.0, 0.1, 1000, "Butterworth cut-off of the inputs, Hz");
  s.integer("solver.max_iterations", solver.max_iterations, 0, 100000, "L-BFGS iterations per update (0: unbounded)");
  s.number("solver.gradient_tolerance", solver.gradient_tolerance, 0, 1, "L-BFGS gradient tolerance, N");
  s.text("quad_acceleration_source", "state", {"state", "imu"},
         "a_Q from the state's measured acceleration or from the IMU's specific force");
  return s;
}

Eigen::Vector3d eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

int run(std::vector<std::string> args) {
  runtime::Params params = runtime::load_participant_params(
      estimator_schema(), runtime::config_dir() + "/estimator.yaml", args);
  auto node_options = runtime::node_options_from_args("estimator", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  estimator::ExternalForceEstimatorParams p = control_config::estimator_of(vehicle);
  p.window.size = static_cast<int>(params.integer("window.size"));
  p.window.huber_threshold = params.number("window.huber_threshold");
  p.window.regularization = params.number("window.regularization");
  p.window.regularization_threshold = params.number("window.regularization_threshold");
  p.filter = indi::ButterworthParams{params.number("filter.cutoff_hz"), params.number("rate_hz")};
  p.solver.max_iterations = static_cast<int>(params.integer("solver.max_iterations"));
  p.solver.gradient_tolerance = params.number("solver.gradient_tolerance");
  try {
    p.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError("", 0, "estimator parameters", error.what());
  }
  const bool acceleration_from_imu = params.text("quad_acceleration_source") == "imu";
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / params.number("rate_hz")));
  estimator::ExternalForceEstimator force_estimator(p);

  runtime::Node node(node_options);
  auto state = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto rotors = node.subscribe<msg::RotorSpeeds>(node.ns("rotor_speeds"), QosProfile::Sensor);
  std::shared_ptr<runtime::Subscription<msg::ImuSample>> imu;
  if (acceleration_from_imu) imu = node.subscribe<msg::ImuSample>(node.ns("imu"), QosProfile::Sensor);
  auto forces_pub = node.publisher<msg::ExternalForces>(node.ns("external_forces"), QosProfile::Sensor);

  uint64_t skipped = 0, published = 0;
  node.every(period, [&] {
    const auto s = state->latest();
    const auto n = rotors->latest();
    if (!s || !n) return;
    estimator::ForceSample sample;
    const auto& q = s->quad_attitude();
    sample.attitude = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
    sample.quad_acceleration = eigen(s->quad_acceleration());
    if (imu) {
      const auto m = imu->latest();
      if (!m) return;
      sample.quad_acceleration =
          sample.attitude * eigen(m->linear_acceleration()) - vehicle.gravity * Eigen::Vector3d::UnitZ();
    }
    sample.payload_acceleration = eigen(s->payload_acceleration());
    sample.cable_direction = eigen(s->cable_direction());
    const auto& speeds = n->rotor_speeds();
    sample.rotor_speeds = Eigen::Vector4d(speeds[0], speeds[1], speeds[2], speeds[3]);
    const estimator::ExternalForces& f = force_estimator.update(sample);
    if (!f.quad.allFinite() || !f.payload.allFinite()) {
      ++skipped;
      spdlog::error("non-finite force estimate skipped ({} so far); estimator reset", skipped);
      force_estimator.reset();
      return;
    }
    msg::ExternalForces out;
    out.header().stamp_ns(node.now_ns());
    out.force_quad(runtime::vector3(f.quad.x(), f.quad.y(), f.quad.z()));
    out.force_payload(runtime::vector3(f.payload.x(), f.payload.y(), f.payload.z()));
    if (forces_pub->publish(out)) ++published;
  });
  node.set_state(msg::PARTICIPANT_RUNNING, "estimating");
  node.spin();
  std::printf("estimator: %llu estimates published, %llu non-finite skipped, %llu samples rejected\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(skipped),
              static_cast<unsigned long long>(node.counters().rejected.load()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runtime::participant_main("autotrans-estimator", argc, argv, run); }
