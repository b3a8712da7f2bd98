#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/control_reference/figure_eight.hpp"

using autotrans::control_reference::FigureEight;
using autotrans::control_reference::FigureEightParams;

namespace {

struct Profile {
  double v_max, a_max;
};
// AutoTrans Table II.
const Profile kProfiles[] = {{1.5, 2.1}, {2.5, 3.7}, {4.0, 5.7}, {5.9, 9.0}};

FigureEightParams params_for(const Profile& p) {
  FigureEightParams params;
  params.max_speed = p.v_max;
  params.max_acceleration = p.a_max;
  params.centre = Eigen::Vector3d(1, -2, 1.5);
  return params;
}

}  // namespace

TEST(FigureEight, SampledPeakSpeedAndAccelerationMatchTheTableIIProfiles) {
  for (const Profile& p : kProfiles) {
    const FigureEight eight(params_for(p));
    const autotrans::planner::PayloadTrajectory trajectory = eight.trajectory();
    double v_peak = 0, a_peak = 0, v_peak_poly = 0, a_peak_poly = 0;
    for (double t = 0; t <= eight.duration(); t += 1e-3) {
      v_peak = std::max(v_peak, eight.derivative(t, 1).norm());
      a_peak = std::max(a_peak, eight.derivative(t, 2).norm());
      v_peak_poly = std::max(v_peak_poly, trajectory.derivative(t, 1).norm());
      a_peak_poly = std::max(a_peak_poly, trajectory.derivative(t, 2).norm());
    }
    std::printf("v_max %.1f a_max %.1f: A %.3f m, omega %.4f rad/s, T %.2f s; peaks %.4f m/s %.4f m/s^2\n", p.v_max,
                p.a_max, eight.amplitude(), eight.frequency(), eight.duration(), v_peak, a_peak);
    EXPECT_NEAR(v_peak, p.v_max, 0.02 * p.v_max);
    EXPECT_NEAR(a_peak, p.a_max, 0.02 * p.a_max);
    EXPECT_NEAR(v_peak_poly, p.v_max, 0.02 * p.v_max);
    EXPECT_NEAR(a_peak_poly, p.a_max, 0.02 * p.a_max);
  }
}

TEST(FigureEight, DerivativesAgreeWithFiniteDifferences) {
  const FigureEight eight(params_for(kProfiles[2]));
  const double h = 1e-5;
  // one time on each ramp and one in the middle
  for (double t : {0.3 * eight.ramp_time(), 0.5 * eight.duration(), eight.duration() - 0.4 * eight.ramp_time()}) {
    for (int order = 0; order < 5; ++order) {
      const Eigen::Vector3d fd = (eight.derivative(t + h, order) - eight.derivative(t - h, order)) / (2 * h);
      const Eigen::Vector3d exact = eight.derivative(t, order + 1);
      EXPECT_LT((fd - exact).norm(), 1e-6 * std::max(1.0, exact.norm())) << "t " << t << " order " << order + 1;
    }
  }
}

TEST(FigureEight, StartsAndEndsAtRestAtTheCentreAndIsSmoothAcrossTheRamps) {
  const FigureEightParams params = params_for(kProfiles[1]);
  const FigureEight eight(params);
  for (double t : {0.0, eight.duration()}) {
    EXPECT_LT((eight.derivative(t, 0) - params.centre).norm(), 1e-9);
    for (int order = 1; order <= 3; ++order) EXPECT_LT(eight.derivative(t, order).norm(), 1e-9);
  }
  // continuity up to the snap at the ramp joints
  for (double joint : {eight.ramp_time(), eight.duration() - eight.ramp_time()})
    for (int order = 0; order <= 4; ++order) {
      const double jump = (eight.derivative(joint + 1e-9, order) - eight.derivative(joint - 1e-9, order)).norm();
      EXPECT_LT(jump, 1e-6) << "order " << order << " at " << joint;
    }
}

TEST(FigureEight, PolynomialPiecesReproduceTheAnalyticPath) {
  const FigureEight eight(params_for(kProfiles[3]));
  const autotrans::planner::PayloadTrajectory trajectory = eight.trajectory();
  EXPECT_EQ(trajectory.degree(), 7);
  EXPECT_NEAR(trajectory.duration(), eight.duration(), 1e-9);
  double position_error = 0, acceleration_error = 0;
  for (double t = 0; t <= eight.duration(); t += 0.0037) {
    position_error = std::max(position_error, (trajectory.derivative(t, 0) - eight.derivative(t, 0)).norm());
    acceleration_error = std::max(acceleration_error, (trajectory.derivative(t, 2) - eight.derivative(t, 2)).norm());
  }
  EXPECT_LT(position_error, 1e-7);      // m
  EXPECT_LT(acceleration_error, 1e-4);  // m/s^2
}

TEST(FigureEight, RejectsNonPositiveSpeed) {
  FigureEightParams params;
  params.max_speed = 0;
  EXPECT_THROW(FigureEight{params}, std::invalid_argument);
}
