// The yaw reference stays continuous and within its rate limit whatever the trajectories ask.
#include "autotrans/control_reference/yaw_limiter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "autotrans/control_reference/trajectory_schedule.hpp"

using namespace autotrans;
using control_reference::YawLimiter;
using control_reference::yaw_difference;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int64_t kMillisecond = 1'000'000;
double deg(double d) { return d * kPi / 180.0; }
double zxy_yaw_of(const nmpc::ReferencePoint& p) {
  const nmpc::State& x = p.state;
  return control_reference::zxy_yaw(Eigen::Quaterniond(x(18), x(19), x(20), x(21)));
}
}  // namespace

TEST(YawLimiter, DifferenceIsTheShorterWayRound) {
  EXPECT_NEAR(yaw_difference(deg(170), deg(-170)), deg(20), 1e-12);
  EXPECT_NEAR(yaw_difference(deg(-170), deg(170)), deg(-20), 1e-12);
  EXPECT_NEAR(yaw_difference(0.0, deg(120)), deg(120), 1e-12);
  EXPECT_NEAR(yaw_difference(0.0, kPi), kPi, 1e-12);  // a half turn is +pi, never -pi
  EXPECT_NEAR(yaw_difference(deg(10), deg(10) + 4.0 * kPi), 0.0, 1e-12);
  EXPECT_THROW(YawLimiter(0.0), std::invalid_argument);
  EXPECT_THROW(YawLimiter(std::nan("")), std::invalid_argument);
}

TEST(YawLimiter, AHundredAndTwentyDegreeJumpIsFlownAtTheRateLimit) {
  YawLimiter yaw(1.0);  // rad/s
  yaw.reset(0.0, 0);
  // The target jumps by 120 degrees at once; each 10 ms cycle moves at most 10 mrad.
  double previous = yaw.reference();
  int64_t t = 0;
  for (int cycle = 1; cycle <= 300; ++cycle) {
    t += 10 * kMillisecond;
    const double now = yaw.update(deg(120), t);
    EXPECT_LE(std::abs(yaw_difference(previous, now)), 0.01 + 1e-12) << "cycle " << cycle;
    previous = now;
  }
  EXPECT_NEAR(yaw.reference(), deg(120), 1e-12);  // 2.094 rad reached after 2.09 s, held since
  // Half way: 1 s after the jump it was at 1 rad.
  yaw.reset(0.0, 0);
  EXPECT_NEAR(yaw.update(deg(120), 1000 * kMillisecond), 1.0, 1e-12);
}

TEST(YawLimiter, CrossingTheHalfTurnStaysContinuous) {
  YawLimiter yaw(2.0);
  yaw.reset(deg(170), 0);
  double previous = yaw.reference();
  for (int cycle = 1; cycle <= 50; ++cycle) {
    const double now = yaw.update(deg(-170), cycle * 10 * kMillisecond);
    // Through 180 degrees (20 degrees), never back through 0 (340 degrees).
    EXPECT_GT(yaw_difference(previous, now), -1e-12);
    EXPECT_LE(yaw_difference(previous, now), 0.02 + 1e-12);
    EXPECT_GT(std::abs(now), deg(169.999));
    previous = now;
  }
  EXPECT_NEAR(yaw_difference(yaw.reference(), deg(-170)), 0.0, 1e-12);
}

TEST(YawLimiter, ClockGoingBackDoesNotMoveItAndFirstUpdateStartsAtTheTarget) {
  YawLimiter yaw(1.0);
  EXPECT_FALSE(yaw.started());
  EXPECT_NEAR(yaw.update(0.5, 5 * kMillisecond), 0.5, 1e-15);
  EXPECT_TRUE(yaw.started());
  EXPECT_NEAR(yaw.update(2.0, 2 * kMillisecond), 0.5, 1e-15);    // earlier than the last call
  EXPECT_NEAR(yaw.update(2.0, 105 * kMillisecond), 0.6, 1e-12);  // 100 ms after the latest time
  EXPECT_NEAR(yaw.predict(2.0, 0.5), 1.1, 1e-12);
  EXPECT_NEAR(yaw.predict(2.0, -1.0), 0.6, 1e-12);
}

// Through the schedule: a replan asks for a heading 150 degrees away; the horizon's
// attitude references turn at the rate limit instead of jumping at the switch.
TEST(YawLimiter, HorizonAcrossAYawChangingReplanTurnsAtTheRate) {
  planner::PolynomialPiece piece;
  piece.duration = 10.0;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 6);
  piece.coefficients(2, 0) = 1.0;  // hover at (0, 0, 1)
  const planner::PayloadTrajectory hover({piece});
  const control_reference::ReferenceSampler sampler{nmpc::ModelParams{}};
  control_reference::TrajectorySchedule schedule;
  schedule.receive({hover, 0, 0.0});
  schedule.receive({hover, 200 * kMillisecond, deg(150)});
  YawLimiter yaw(1.0);
  yaw.reset(0.0, 0);
  std::vector<nmpc::ReferencePoint> nodes(21);
  yaw.update(0.0, 100 * kMillisecond);
  schedule.sample(sampler, 100 * kMillisecond, 0.04, yaw, nodes);  // nodes at 0.10 .. 0.90 s
  for (size_t k = 0; k < nodes.size(); ++k) {
    const double t = 0.1 + 0.04 * static_cast<double>(k);
    const double expected = t < 0.2 - 1e-9 ? 0.0 : std::min(deg(150), 1.0 * (t - 0.1));
    EXPECT_NEAR(zxy_yaw_of(nodes[k]), expected, 1e-9) << "node " << k;
  }
  // Without the limiter the switch is a 150-degree step between two nodes.
  schedule.sample(sampler, 100 * kMillisecond, 0.04, nodes);
  EXPECT_NEAR(std::abs(yaw_difference(zxy_yaw_of(nodes[2]), zxy_yaw_of(nodes[3]))), deg(150), 1e-9);
}
