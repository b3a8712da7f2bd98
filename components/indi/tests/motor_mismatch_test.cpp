// The rate loop against a true motor time constant 0.5x to 2.5x the model's
// (mismatch.time_constant_scale of config/sim.yaml), flying the manoeuvre of
// manoeuvre.hpp (roll and pitch doublets of 1.5 rad/s, a 1 rad/s yaw-rate step,
// both doublets together while yawing) on autotrans_sim with its noise, latency
// and unknown mount. README "Motor time constant" has the analysis and the table
// the disabled study below prints (run with --gtest_also_run_disabled_tests,
// VARIANT=<name> for one row group).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "autotrans/indi/indi_controller.hpp"
#include "autotrans/indi/rate_pid.hpp"
#include "manoeuvre.hpp"

using namespace autotrans::indi;
using namespace autotrans::indi::test_support;

struct Variant {
  const char* name;
  std::function<void(IndiParams&)> set;
};

TEST(MotorMismatchStudy, DISABLED_Table) {
  const auto vehicle = nominal_vehicle();
  const std::vector<Variant> variants = {
      {"baseline", [](IndiParams&) {}},
      {"est", [](IndiParams& p) { p.estimate_time_constant = true; }},
      {"est+comp", [](IndiParams& p) { p.estimate_time_constant = true; p.compensate_motor_lag = true; }},
  };

  const char* only = std::getenv("VARIANT");
  const double amplitude = std::getenv("AMPLITUDE") ? std::atof(std::getenv("AMPLITUDE")) : 1.5;  // rad/s
  for (const Variant& v : variants) {
    if (only && std::string(only) != v.name) continue;
    for (double scale : {0.5, 1.0, 1.75, 2.0, 2.5}) {
      IndiParams params = indi_params_of(vehicle);
      params.estimate_time_constant = false;  // every variant starts from the paper's form
      params.compensate_motor_lag = false;
      v.set(params);
      IndiController indi(params);
      const ManoeuvreResult r = fly_manoeuvre([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d& n) {
        return indi.update(c, gyro, n).allocation.rotor_speeds;
      }, scale, amplitude);
      std::printf("%-22s %.2f rms %.3f %.3f %.3f max %5.2f %5.2f %5.2f yaw %.3f tilt %.2f tau %.4f %s\n", v.name, scale,
                  r.rms_error.x(), r.rms_error.y(), r.rms_error.z(), r.max_error.x(), r.max_error.y(), r.max_error.z(),
                  r.yaw_step_error, r.max_tilt, indi.time_constant(), r.diverged ? "DIVERGED" : "ok");
    }
  }
  if (only && std::string(only) != "pid") return;
  for (double scale : {0.5, 1.0, 1.75, 2.0, 2.5}) {
    RatePidParams params;
    params.loop = rate_loop_of(vehicle);
    params.gains.p = Eigen::Vector3d(30, 30, 5);  // config/indi.yaml
    params.gains.i = Eigen::Vector3d(150, 150, 10);
    params.gains.integral_limit = Eigen::Vector3d(20, 20, 10);
    RatePid pid(params);
    const ManoeuvreResult r = fly_manoeuvre([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d&) {
      return pid.update(c, gyro).allocation.rotor_speeds;
    }, scale, amplitude);
    std::printf("%-22s %.2f rms %.3f %.3f %.3f max %5.2f %5.2f %5.2f yaw %.3f tilt %.2f %s\n", "pid (config)", scale,
                r.rms_error.x(), r.rms_error.y(), r.rms_error.z(), r.max_error.x(), r.max_error.y(), r.max_error.z(),
                r.yaw_step_error, r.max_tilt, r.diverged ? "DIVERGED" : "ok");
  }
}

namespace {

IndiParams indi_params() { return indi_params_of(nominal_vehicle()); }

// The controller as it was before the motor time constant work: no estimate, no
// compensation, G2 against the filtered measured speeds with the model's tau_m.
IndiParams paper_form_params() {
  IndiParams params = indi_params();
  params.estimate_time_constant = false;
  params.compensate_motor_lag = false;
  return params;
}

struct Flight {
  ManoeuvreResult result;
  double time_constant = 0;  // tau_hat at the end, s
};

Flight fly(const IndiParams& params, double scale) {
  IndiController indi(params);
  Flight flight;
  flight.result = fly_manoeuvre([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d& n) {
    return indi.update(c, gyro, n).allocation.rotor_speeds;
  }, scale);
  flight.time_constant = indi.time_constant();
  return flight;
}

void print(const char* name, double scale, const Flight& f) {
  const ManoeuvreResult& r = f.result;
  std::printf("%s, time constant x%.2f: rms rate error (%.3f, %.3f, %.3f) rad/s, max (%.2f, %.2f, %.2f) rad/s, "
              "yaw step %.3f rad/s, tilt %.2f rad, tau_hat %.4f s%s\n",
              name, scale, r.rms_error.x(), r.rms_error.y(), r.rms_error.z(), r.max_error.x(), r.max_error.y(),
              r.max_error.z(), r.yaw_step_error, r.max_tilt, f.time_constant, r.diverged ? ", DIVERGED" : "");
}

}  // namespace

// The default controller (tau estimated online, slow motors compensated) flies the
// same manoeuvre equally well from half to two and a half times the model's motor
// time constant, and its estimate finds the true one.
TEST(MotorMismatch, IndiFliesTheManoeuvreFromHalfToTwoAndAHalfTimesTheMotorTimeConstant) {
  const double nominal = nominal_vehicle().rotor.time_constant;
  for (double scale : {0.5, 1.0, 1.75, 2.5}) {
    const Flight f = fly(indi_params(), scale);
    print("INDI", scale, f);
    const ManoeuvreResult& r = f.result;
    EXPECT_FALSE(r.diverged) << scale;
    // Measured 0.50-0.65 (roll), 0.53-0.68 (pitch): mostly the doublets' 3 rad/s steps.
    EXPECT_LT(r.rms_error.head<2>().maxCoeff(), 0.75) << scale;
    EXPECT_LT(r.rms_error.z(), 0.12) << scale;  // measured 0.095-0.097
    // No oscillation: the largest error is the commanded 3 rad/s reversal of a doublet.
    EXPECT_LT(r.max_error.head<2>().maxCoeff(), 3.5) << scale;
    EXPECT_LT(r.yaw_step_error, 0.06) << scale;  // measured 0.036-0.042
    EXPECT_NEAR(f.time_constant, scale * nominal, 0.03 * scale * nominal) << scale;
  }
}

// At the nominal motor the default controller is at least as good as the paper's
// form was, and far better in yaw; at 2.5x the paper's form oscillates in roll and
// pitch (the cliff this work removes).
TEST(MotorMismatch, NoRegressionAtTheNominalMotorAndTheCliffIsGone) {
  const Flight now = fly(indi_params(), 1.0), before = fly(paper_form_params(), 1.0);
  print("INDI", 1.0, now);
  print("paper form", 1.0, before);
  for (int axis = 0; axis < 2; ++axis) EXPECT_LT(now.result.rms_error(axis), 1.01 * before.result.rms_error(axis)) << axis;
  EXPECT_LT(now.result.rms_error.z(), 0.7 * before.result.rms_error.z());  // 0.097 vs 0.172
  EXPECT_LT(now.result.yaw_step_error, 0.5 * before.result.yaw_step_error);  // 0.042 vs 0.200

  const Flight slow_now = fly(indi_params(), 2.5), slow_before = fly(paper_form_params(), 2.5);
  print("INDI", 2.5, slow_now);
  print("paper form", 2.5, slow_before);
  EXPECT_GT(slow_before.result.max_error.head<2>().maxCoeff(), 8.0);  // measured 11.7
  EXPECT_GT(slow_before.result.rms_error.head<2>().maxCoeff(), 1.5);  // measured 2.4
  EXPECT_GT(slow_before.result.yaw_step_error, 0.5);                  // measured 0.99
  EXPECT_LT(slow_now.result.rms_error.head<2>().maxCoeff(), 0.4 * slow_before.result.rms_error.head<2>().maxCoeff());
}

// With the estimate off (tau_hat = tau_m) the compensation's ratio is 1 and the G2
// term runs against the motor model, n_model += (1 - e^{-T/tau_m}) (n_c - n_model)
// after every command; its commands differ from the paper's form (G2 against the
// filtered measured speeds) once the rotors move.
TEST(MotorMismatch, CompensationAtTheModelsTimeConstantRunsTheMotorModel) {
  IndiParams compensated = indi_params();
  compensated.estimate_time_constant = false;
  IndiController a(compensated), c(paper_form_params());
  const double gain = 1.0 - std::exp(-1.0 / (compensated.filter.sample_rate_hz * nominal_vehicle().rotor.time_constant));
  RateCommand command;
  command.collective_thrust = 14.06;
  double largest_difference = 0;
  Eigen::Vector4d model = Eigen::Vector4d::Constant(2075.0);
  for (int k = 0; k < 200; ++k) {
    command.body_rates = Eigen::Vector3d(0.5, -0.3, k < 100 ? 1.0 : -1.0);
    const Eigen::Vector3d gyro(0.01 * k, 0.0, 0.002 * k);
    const Eigen::Vector4d speeds = Eigen::Vector4d::Constant(2075.0) + Eigen::Vector4d(1, -1, 1, -1) * 0.1 * k;
    const Eigen::Vector4d na = a.update(command, gyro, speeds).allocation.rotor_speeds;
    const Eigen::Vector4d nc = c.update(command, gyro, speeds).allocation.rotor_speeds;
    if (k == 0) model = speeds;  // the first update starts the model at the measured speeds
    model += gain * (na - model);
    ASSERT_LT((a.modelled_rotor_speeds() - model).cwiseAbs().maxCoeff(), 1e-9) << k;
    largest_difference = std::max(largest_difference, (na - nc).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_difference, 1.0);  // rad/s
  EXPECT_DOUBLE_EQ(a.time_constant(), nominal_vehicle().rotor.time_constant);
}

// The same manoeuvre with 2 rad/s doublets: the paper's form tips over (tilt > 1.2 rad)
// at 1.75x and 2x, the reviewer's cliff; the default flies both as it flies 1x.
TEST(MotorMismatch, AtTwoRadiansPerSecondThePaperFormTipsOverAndTheDefaultDoesNot) {
  auto fly_at = [](const IndiParams& params, double scale) {
    IndiController indi(params);
    return fly_manoeuvre([&](const RateCommand& c, const Eigen::Vector3d& gyro, const Eigen::Vector4d& n) {
      return indi.update(c, gyro, n).allocation.rotor_speeds;
    }, scale, 2.0);
  };
  const ManoeuvreResult nominal = fly_at(indi_params(), 1.0);
  for (double scale : {1.75, 2.0}) {
    const ManoeuvreResult now = fly_at(indi_params(), scale), before = fly_at(paper_form_params(), scale);
    std::printf("2 rad/s doublets, x%.2f: default rms (%.3f, %.3f, %.3f) tilt %.2f%s; paper form tilt %.2f%s at %.2f s\n",
                scale, now.rms_error.x(), now.rms_error.y(), now.rms_error.z(), now.max_tilt,
                now.diverged ? " DIVERGED" : "", before.max_tilt, before.diverged ? " DIVERGED" : "", before.end_time);
    EXPECT_TRUE(before.diverged) << scale;
    EXPECT_FALSE(now.diverged) << scale;
    // Measured 1.23-1.51 roll/pitch, 0.150 yaw, against 1.22/1.54/0.155 at 1x.
    EXPECT_LT(now.rms_error.head<2>().maxCoeff(), 1.05 * nominal.rms_error.head<2>().maxCoeff()) << scale;
    EXPECT_LT(now.rms_error.z(), 0.2) << scale;
    EXPECT_LT(now.yaw_step_error, 0.1) << scale;  // measured 0.070
  }
}
