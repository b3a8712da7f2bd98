// Every parameter check names its field.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "autotrans/indi/indi_controller.hpp"
#include "test_vehicle.hpp"

using namespace autotrans::indi;

namespace {

void expect_rejected(const std::function<void()>& call, const std::string& field) {
  try {
    call();
    ADD_FAILURE() << field << " accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(IndiParams, ValidateNamesTheField) {
  const IndiParams good = test_support::indi_params_of(test_support::nominal_vehicle());
  EXPECT_NO_THROW(good.validate());
  auto check = [&](const std::string& field, const std::function<void(IndiParams&)>& spoil) {
    IndiParams p = good;
    spoil(p);
    expect_rejected([&] { p.validate(); }, field);
    expect_rejected([&] { IndiController controller(p); }, field);
  };
  check("thrust_coefficient", [](IndiParams& p) { p.loop.propeller.thrust_coefficient = 0; });
  check("drag_coefficient", [](IndiParams& p) { p.loop.propeller.drag_coefficient = -1; });
  check("arm_length", [](IndiParams& p) { p.loop.propeller.arm_length = 0; });
  check("arm_angle", [](IndiParams& p) { p.loop.propeller.arm_angle = 2.0; });
  check("rotor_inertia", [](IndiParams& p) { p.loop.propeller.rotor_inertia = -1e-5; });
  check("time_constant", [](IndiParams& p) { p.loop.propeller.time_constant = 0; });
  check("min_speed", [](IndiParams& p) { p.loop.propeller.min_speed = -1; });
  check("max_speed", [](IndiParams& p) { p.loop.propeller.max_speed = p.loop.propeller.min_speed; });
  check("inertia", [](IndiParams& p) { p.loop.inertia(0, 1) = 1.0; });
  check("inertia", [](IndiParams& p) { p.loop.inertia(2, 2) = -1.0; });
  check("rate_gain", [](IndiParams& p) { p.loop.rate_gain.y() = 0; });
  check("cutoff_hz", [](IndiParams& p) { p.filter.cutoff_hz = 300; });
  check("sample_rate_hz", [](IndiParams& p) { p.filter.sample_rate_hz = 0; });
  check("time_constant_estimator.forgetting_time", [](IndiParams& p) { p.time_constant_estimator.forgetting_time = 0; });
  check("time_constant_estimator.command_delay_samples",
        [](IndiParams& p) { p.time_constant_estimator.command_delay_samples = -1; });
}
