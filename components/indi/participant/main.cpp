// autotrans-indi: the angular-rate loop on the bus (glue only; the controllers are
// autotrans_indi). mode: indi runs IndiController (INDI, section V.C), mode: plain
// the baseline RatePid (ArduPilot-form rate PID, rate_pid.hpp) of the ablation.
//
// Reads <vehicle>/imu (gyro and accelerometer, body frame), <vehicle>/rotor_speeds,
// <vehicle>/rate_thrust_command and <vehicle>/state; publishes <vehicle>/motor_command
// every 1/rate_hz seconds of the node's clock (the IMU rate) once a command has arrived.
// A non-finite rotor command is counted and not published (the INDI filters are reset
// on the next measurements).
//
// Stale inputs (docs/reliability.md; the rules in input_selection.hpp): rotor speeds
// older than rotor_speeds_max_age_s make INDI fall back to the rate PID; a gyro older
// than imu_max_age_s stops the commands, so that the flight controller's failsafe takes
// over. NMPC gone: a rate_thrust_command older than failsafe.command_max_age_s by the
// clock in use is not flown; the loop flies LevelHold (level_hold.hpp) instead: level,
// and hold the height of that moment on the state, or, when the state is older than
// failsafe.state_max_age_s too, brake and descend at failsafe.descent_speed on the gyro
// and accelerometer. The heartbeat says which (DEGRADED) until the inputs are fresh.
//
//   autotrans-indi [--config FILE] [--set key=value ...] [runtime flags]
#include <cmath>
#include <cstdio>

#include "autotrans/control_config/vehicle_models.hpp"
#include "autotrans/runtime/participant_args.hpp"
#include "autotrans/vehicle/vehicle.hpp"
#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/indi/input_selection.hpp"
#include "autotrans/indi/level_hold.hpp"
#include "autotrans/indi/rate_pid.hpp"
#include "autotrans/runtime/node.hpp"

using namespace autotrans;
using runtime::ConfigError;
using runtime::QosProfile;

namespace {

runtime::ParamSchema indi_schema() {
  const indi::RateLoopParams loop;
  runtime::ParamSchema s;
  s.text("mode", "indi", {"indi", "plain"}, "indi: INDI; plain: the baseline rate PID (ablation)");
  s.number("rate_hz", 500, 10, 10000, "update rate, Hz (the IMU rate; also the filters' sample rate)");
  s.number("rate_gain.x", loop.rate_gain.x(), 1e-3, 1e4, "K_omega roll, 1/s");
  s.number("rate_gain.y", loop.rate_gain.y(), 1e-3, 1e4, "K_omega pitch, 1/s");
  s.number("rate_gain.z", loop.rate_gain.z(), 1e-3, 1e4, "K_omega yaw, 1/s");
  s.number("filter.cutoff_hz", 10.0, 0.1, 1000, "Butterworth cut-off of gyro and rotor speeds, Hz (indi)");
  const indi::IndiParams indi_defaults;
  const indi::MotorTimeConstantEstimatorParams& e = indi_defaults.time_constant_estimator;
  s.boolean("motor.estimate_time_constant", indi_defaults.estimate_time_constant,
            "estimate the motor time constant online (indi)");
  s.boolean("motor.compensate_lag", indi_defaults.compensate_motor_lag,
            "drive motors slower than the model harder, by the estimated ratio (indi)");
  s.integer("motor.estimator.command_delay_samples", e.command_delay_samples, 0, 8,
            "samples from a command to the measured speed it moves (indi)");
  s.number("motor.estimator.forgetting_time", e.forgetting_time, 0.01, 1000, "forgetting time of the fit, s (indi)");
  const indi::RatePidParams pid;
  for (const auto& [axis, index] : {std::pair<const char*, int>{"roll_pitch", 0}, {"yaw", 2}}) {
    const std::string k = std::string("pid.") + axis + ".";
    s.number(k + "p", pid.gains.p(index), 1e-3, 1e4, "K_p, 1/s (plain)");
    s.number(k + "i", pid.gains.i(index), 0, 1e5, "K_i, 1/s^2 (plain)");
    s.number(k + "imax", pid.gains.integral_limit(index), 0, 1e4, "integrator limit I_max, rad/s^2 (plain)");
    s.number(k + "d", pid.gains.d(index), 0, 10, "K_d on the measured angular acceleration (plain)");
    s.number(k + "ff", pid.gains.feedforward(index), 0, 100, "K_ff on the commanded rate, 1/s (plain)");
  }
  s.number("pid.gyro_cutoff_hz", pid.gyro_cutoff_hz, 0.1, 1000, "second-order low-pass on the gyro, Hz (plain)");
  s.number("pid.derivative_cutoff_hz", pid.derivative_cutoff_hz, 0.1, 1000,
           "first-order low-pass on the measured angular acceleration, Hz (plain)");
  const indi::LevelHoldParams f;
  s.number("imu_max_age_s", 0.02, 1e-3, 10, "an older gyro sample is not flown on: nothing is commanded, s");
  s.number("rotor_speeds_max_age_s", 0.02, 1e-3, 10, "with older rotor speeds INDI falls back to the rate PID, s");
  s.number("failsafe.command_max_age_s", 0.05, 1e-3, 10, "a rate_thrust_command older than this is not flown, s");
  s.number("failsafe.state_max_age_s", 0.05, 1e-3, 10, "the failsafe holds on a state no older than this, s");
  s.number("failsafe.level_gain", f.level_gain, 1e-3, 100, "k_level, 1/s");
  s.number("failsafe.max_rate", f.max_rate, 1e-3, 100, "levelling rate limit per body axis, rad/s");
  s.number("failsafe.position_gain", f.position_gain, 0, 100, "height hold k_p, 1/s^2");
  s.number("failsafe.velocity_gain", f.velocity_gain, 1e-3, 100, "vertical velocity k_d, 1/s");
  s.number("failsafe.integral_gain", f.integral_gain, 0, 100, "height hold k_i, 1/s^3");
  s.number("failsafe.integral_limit", f.integral_limit, 0, 100, "bound on the integral's acceleration, m/s^2");
  s.number("failsafe.descent_speed", f.descent_speed, 1e-3, 10, "descent without state, m/s");
  s.number("failsafe.descent_delay", f.descent_delay, 0, 60, "without state, v_z is held at 0 this long before the descent, s");
  s.number("failsafe.brake_gain", f.brake_gain, 0, 100, "without state, k_brake on the integrated horizontal velocity, 1/s");
  s.number("failsafe.max_brake_acceleration", f.max_brake_acceleration, 0, 20, "its bound, m/s^2");
  s.number("failsafe.brake_duration", f.brake_duration, 0, 60, "without state, braking stops after this long, s");
  return s;
}

Eigen::Vector3d eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

int run(std::vector<std::string> args) {
  runtime::Params params = runtime::load_participant_params(
      indi_schema(), runtime::config_dir() + "/indi.yaml", args);
  auto node_options = runtime::node_options_from_args("indi", args);
  if (!args.empty()) throw ConfigError("", 0, args[0], "unexpected argument");
  const vehicle::Vehicle vehicle = vehicle::load_vehicle_file(runtime::config_dir() + "/vehicle.yaml");
  indi::IndiParams p;
  p.loop = control_config::rate_loop_of(vehicle);
  p.loop.rate_gain = Eigen::Vector3d(params.number("rate_gain.x"), params.number("rate_gain.y"),
                                     params.number("rate_gain.z"));
  p.filter = indi::ButterworthParams{params.number("filter.cutoff_hz"), params.number("rate_hz")};
  p.estimate_time_constant = params.boolean("motor.estimate_time_constant");
  p.compensate_motor_lag = params.boolean("motor.compensate_lag");
  p.time_constant_estimator.command_delay_samples = static_cast<int>(params.integer("motor.estimator.command_delay_samples"));
  p.time_constant_estimator.forgetting_time = params.number("motor.estimator.forgetting_time");
  try {
    p.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError("", 0, "indi parameters", error.what());
  }
  indi::RatePidParams pid_params;
  pid_params.loop = p.loop;
  pid_params.sample_rate_hz = params.number("rate_hz");
  pid_params.gyro_cutoff_hz = params.number("pid.gyro_cutoff_hz");
  pid_params.derivative_cutoff_hz = params.number("pid.derivative_cutoff_hz");
  auto per_axis = [&](const char* term) {
    const double roll_pitch = params.number(std::string("pid.roll_pitch.") + term);
    return Eigen::Vector3d(roll_pitch, roll_pitch, params.number(std::string("pid.yaw.") + term));
  };
  pid_params.gains = {per_axis("p"), per_axis("i"), per_axis("imax"), per_axis("d"), per_axis("ff")};
  try {
    pid_params.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError("", 0, "pid parameters", error.what());
  }
  indi::LevelHoldParams failsafe_params;
  failsafe_params.mass = vehicle.quad_mass + vehicle.payload_mass;
  failsafe_params.gravity = vehicle.gravity;
  failsafe_params.thrust_min = vehicle.thrust_min;
  failsafe_params.thrust_max = vehicle.thrust_max;
  for (auto [key, field] : {std::pair<const char*, double*>{"level_gain", &failsafe_params.level_gain},
                            {"max_rate", &failsafe_params.max_rate},
                            {"position_gain", &failsafe_params.position_gain},
                            {"velocity_gain", &failsafe_params.velocity_gain},
                            {"integral_gain", &failsafe_params.integral_gain},
                            {"integral_limit", &failsafe_params.integral_limit},
                            {"descent_speed", &failsafe_params.descent_speed},
                            {"descent_delay", &failsafe_params.descent_delay},
                            {"brake_gain", &failsafe_params.brake_gain},
                            {"max_brake_acceleration", &failsafe_params.max_brake_acceleration},
                            {"brake_duration", &failsafe_params.brake_duration}})
    *field = params.number(std::string("failsafe.") + key);
  try {
    failsafe_params.validate();
  } catch (const std::invalid_argument& error) {
    throw ConfigError("", 0, "failsafe parameters", error.what());
  }
  const indi::InputLimits limits{params.number("failsafe.command_max_age_s"), params.number("failsafe.state_max_age_s"),
                                  params.number("imu_max_age_s"), params.number("rotor_speeds_max_age_s")};
  indi::LevelHold failsafe(failsafe_params);
  const bool use_indi = params.text("mode") == "indi";
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / params.number("rate_hz")));
  indi::IndiController indi_loop(p);
  indi::RatePid plain_loop(pid_params);

  runtime::Node node(node_options);
  auto imu = node.subscribe<msg::ImuSample>(node.ns("imu"), QosProfile::Sensor);
  auto rotors = node.subscribe<msg::RotorSpeeds>(node.ns("rotor_speeds"), QosProfile::Sensor);
  auto commands = node.subscribe<msg::RateThrustCommand>(node.ns("rate_thrust_command"), QosProfile::Setpoint);
  auto state = node.subscribe<msg::VehicleState>(node.ns("state"), QosProfile::Sensor);
  auto motor_pub = node.publisher<msg::MotorCommand>(node.ns("motor_command"), QosProfile::Setpoint);

  uint64_t skipped = 0, published = 0, failsafe_cycles = 0, pid_fallback_cycles = 0;
  bool reset_needed = true;
  const indi::InputSelection configured{use_indi ? indi::RateLoopKind::kIndi : indi::RateLoopKind::kPid,
                                        indi::CommandSource::kNmpc};
  indi::InputSelection selection = configured;
  const double period_s = 1e-9 * static_cast<double>(period.count());
  auto age_s = [&](const auto& sample) -> std::optional<double> {
    if (!sample) return std::nullopt;
    return 1e-9 * static_cast<double>(node.now_ns() - static_cast<int64_t>(sample->header().stamp_ns()));
  };
  node.every(period, [&] {
    const auto gyro_sample = imu->latest();
    const auto speeds_sample = rotors->latest();
    const auto command_sample = commands->latest();
    if (!command_sample) return;  // nothing is flown before the NMPC's first command
    const auto state_sample = state->latest();
    const indi::InputAges ages{age_s(command_sample), age_s(state_sample), age_s(gyro_sample), age_s(speeds_sample)};
    const indi::InputSelection now = indi::select_inputs(use_indi, ages, limits);
    if (now != selection) {
      const double t = 1e-9 * static_cast<double>(node.now_ns());
      auto age_text = [](const std::optional<double>& age) {
        return age ? fmt::format("{:.3f} s old", *age) : std::string("never received");
      };
      if (now.loop != selection.loop) {
        reset_needed = true;
        if (now.loop == indi::RateLoopKind::kNone)
          spdlog::warn("at t = {:.3f} s: imu {} (limit {:.3f} s): not commanding; the flight controller's failsafe "
                       "takes over", t, age_text(ages.gyro), limits.gyro);
        else if (use_indi && now.loop == indi::RateLoopKind::kPid)
          spdlog::warn("at t = {:.3f} s: rotor_speeds {} (limit {:.3f} s): flying the rate PID instead of INDI", t,
                       age_text(ages.rotor_speeds), limits.rotor_speeds);
        else
          spdlog::info("at t = {:.3f} s: imu and rotor_speeds fresh again: flying {}", t, use_indi ? "INDI" : "the rate PID");
      }
      if (now.source != selection.source) {
        failsafe.reset();
        if (now.source == indi::CommandSource::kNmpc) {
          spdlog::info("at t = {:.3f} s: rate_thrust_command fresh again: flying it", t);
        } else if (now.source == indi::CommandSource::kHold) {
          spdlog::warn("at t = {:.3f} s: rate_thrust_command {} (limit {:.3f} s): levelling, holding the height {:.2f} m", t,
                       age_text(ages.command), limits.command, state_sample->quad_position().z());
        } else {
          spdlog::warn("at t = {:.3f} s: rate_thrust_command {} and no state younger than {:.3f} s: levelling on the "
                       "gyro, braking for {:.1f} s, descending at {:.2f} m/s after {:.1f} s", t, age_text(ages.command),
                       limits.state, failsafe_params.brake_duration, failsafe_params.descent_speed,
                       failsafe_params.descent_delay);
        }
      }
      selection = now;
      const std::string why = indi::describe(selection, use_indi);
      if (why.empty()) node.set_state(msg::PARTICIPANT_RUNNING, use_indi ? "indi" : "plain rate control");
      else node.set_state(msg::PARTICIPANT_DEGRADED, why);
    }
    if (selection.loop == indi::RateLoopKind::kNone) return;
    const Eigen::Vector3d gyro = eigen(gyro_sample->angular_velocity());
    indi::RateCommand command;
    if (selection.source == indi::CommandSource::kNmpc) {
      command.collective_thrust = command_sample->collective_thrust();
      command.body_rates = eigen(command_sample->body_rates());
      command.angular_acceleration = eigen(command_sample->angular_acceleration());
    } else if (selection.source == indi::CommandSource::kHold) {
      const auto& q = state_sample->quad_attitude();
      command = failsafe.hold(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()), state_sample->quad_position().z(),
                              eigen(state_sample->quad_velocity()), period_s);
      ++failsafe_cycles;
    } else {
      command = failsafe.descend(gyro, eigen(gyro_sample->linear_acceleration()), period_s);
      ++failsafe_cycles;
    }
    const bool fly_indi = selection.loop == indi::RateLoopKind::kIndi;
    if (!fly_indi && use_indi) ++pid_fallback_cycles;
    Eigen::Vector4d speeds = Eigen::Vector4d::Zero();
    if (fly_indi) {
      const auto& n = speeds_sample->rotor_speeds();
      speeds = Eigen::Vector4d(n[0], n[1], n[2], n[3]);
    }
    if (reset_needed) {
      if (fly_indi) indi_loop.reset(gyro, speeds);
      else plain_loop.reset(gyro);
      reset_needed = false;
    }
    const Eigen::Vector4d out = fly_indi ? indi_loop.update(command, gyro, speeds).allocation.rotor_speeds
                                         : plain_loop.update(command, gyro).allocation.rotor_speeds;
    if (!out.allFinite()) {
      ++skipped;
      reset_needed = true;
      spdlog::error("non-finite rotor command skipped ({} so far)", skipped);
      return;
    }
    msg::MotorCommand motor;
    motor.header().stamp_ns(node.now_ns());
    motor.header().frame_id("body");
    motor.rotor_speeds({out(0), out(1), out(2), out(3)});
    if (motor_pub->publish(motor)) ++published;
  });
  node.set_state(msg::PARTICIPANT_RUNNING, use_indi ? "indi" : "plain rate control");
  node.spin();
  std::printf("indi (%s): %llu motor commands published, %llu non-finite skipped, %llu samples rejected, %llu failsafe "
              "cycles, %llu rate PID fallback cycles\n",
              use_indi ? "indi" : "plain", static_cast<unsigned long long>(published),
              static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(node.counters().rejected.load()),
              static_cast<unsigned long long>(failsafe_cycles), static_cast<unsigned long long>(pid_fallback_cycles));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runtime::participant_main("autotrans-indi", argc, argv, run); }
