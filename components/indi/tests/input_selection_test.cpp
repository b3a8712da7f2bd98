// The rules of input_selection.hpp: which rate loop and which command autotrans-indi
// flies from the ages of its inputs.
#include "autotrans/indi/input_selection.hpp"

#include <gtest/gtest.h>

using namespace autotrans::indi;

namespace {

const InputLimits kLimits{0.05, 0.05, 0.02, 0.02};
const InputAges kFresh{0.004, 0.01, 0.002, 0.002};

}  // namespace

TEST(InputSelection, FreshInputsFlyTheConfiguredLoopOnTheNmpcsCommand) {
  EXPECT_EQ(select_inputs(true, kFresh, kLimits), (InputSelection{RateLoopKind::kIndi, CommandSource::kNmpc}));
  EXPECT_EQ(select_inputs(false, kFresh, kLimits), (InputSelection{RateLoopKind::kPid, CommandSource::kNmpc}));
  EXPECT_EQ(describe(select_inputs(true, kFresh, kLimits), true), "");
  EXPECT_EQ(describe(select_inputs(false, kFresh, kLimits), false), "");
}

TEST(InputSelection, StaleRotorSpeedsFallBackToTheRatePidAndThePidNeverNeedsThem) {
  for (const std::optional<double> age : {std::optional<double>(0.0201), std::optional<double>()}) {
    InputAges ages = kFresh;
    ages.rotor_speeds = age;
    EXPECT_EQ(select_inputs(true, ages, kLimits).loop, RateLoopKind::kPid);
    EXPECT_EQ(select_inputs(false, ages, kLimits).loop, RateLoopKind::kPid);
    EXPECT_EQ(describe(select_inputs(true, ages, kLimits), true), "rotor_speeds stale: flying the rate PID");
    EXPECT_EQ(describe(select_inputs(false, ages, kLimits), false), "");
  }
  InputAges at_limit = kFresh;
  at_limit.rotor_speeds = 0.02;  // the limit holds inclusively
  EXPECT_EQ(select_inputs(true, at_limit, kLimits).loop, RateLoopKind::kIndi);
}

TEST(InputSelection, AStaleGyroCommandsNothingWhateverElseIsFresh) {
  for (const bool indi_mode : {true, false}) {
    InputAges ages = kFresh;
    ages.gyro = 0.021;
    EXPECT_EQ(select_inputs(indi_mode, ages, kLimits).loop, RateLoopKind::kNone);
    ages.gyro.reset();
    EXPECT_EQ(select_inputs(indi_mode, ages, kLimits).loop, RateLoopKind::kNone);
    EXPECT_EQ(describe(select_inputs(indi_mode, ages, kLimits), indi_mode),
              "imu stale: not commanding (the flight controller's failsafe flies)");
  }
}

TEST(InputSelection, AStaleCommandHoldsOnAFreshStateAndDescendsWithout) {
  InputAges ages = kFresh;
  ages.command = 0.051;
  EXPECT_EQ(select_inputs(true, ages, kLimits), (InputSelection{RateLoopKind::kIndi, CommandSource::kHold}));
  EXPECT_EQ(describe(select_inputs(true, ages, kLimits), true), "rate_thrust_command stale: levelling, holding the height");
  ages.state = 0.051;
  EXPECT_EQ(select_inputs(true, ages, kLimits).source, CommandSource::kDescend);
  ages.state.reset();
  EXPECT_EQ(select_inputs(true, ages, kLimits).source, CommandSource::kDescend);
  // A stale state alone changes nothing: the NMPC's command is flown while it is fresh.
  ages = kFresh;
  ages.state = 10.0;
  EXPECT_EQ(select_inputs(true, ages, kLimits).source, CommandSource::kNmpc);
  // Both faults at once are both named.
  ages = kFresh;
  ages.command = 1.0;
  ages.state = 1.0;
  ages.rotor_speeds = 1.0;
  EXPECT_EQ(describe(select_inputs(true, ages, kLimits), true),
            "rotor_speeds stale: flying the rate PID; rate_thrust_command and state stale: levelling, braking, descending");
}
