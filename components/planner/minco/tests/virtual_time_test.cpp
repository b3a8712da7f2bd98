// Virtual-time map: derivative vs finite differences, C2 seam, inverse, bad input.
#include "autotrans/planner/virtual_time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace autotrans::planner {
namespace {

TEST(VirtualTime, DerivativeMatchesFiniteDifferences) {
  for (double tau : {-6.0, -2.0, -0.7, -1e-3, 0.0, 1e-3, 0.3, 1.5, 8.0}) {
    const double h = 1e-6;
    const double fd = (duration_from_virtual(tau + h) - duration_from_virtual(tau - h)) / (2 * h);
    EXPECT_NEAR(fd, duration_derivative(tau), 1e-6 * duration_derivative(tau)) << tau;
    EXPECT_GT(duration_derivative(tau), 0.0);
    EXPECT_GT(duration_from_virtual(tau), 0.0);
  }
}

TEST(VirtualTime, SeamIsTwiceDifferentiable) {
  // One-sided values and second derivatives (FD of the exact first derivative) agree.
  const double h = 1e-5;
  EXPECT_DOUBLE_EQ(duration_from_virtual(0.0), 1.0);
  EXPECT_NEAR(duration_from_virtual(1e-12), 1.0, 1e-11);
  EXPECT_NEAR(duration_derivative(-1e-12), 1.0, 1e-11);
  EXPECT_NEAR(duration_derivative(1e-12), 1.0, 1e-11);
  const double left = (duration_derivative(0.0) - duration_derivative(-h)) / h;
  const double right = (duration_derivative(h) - duration_derivative(1e-300)) / h;
  EXPECT_NEAR(left, 1.0, 1e-4);
  EXPECT_NEAR(right, 1.0, 1e-4);
}

TEST(VirtualTime, InverseRoundTrips) {
  for (double duration : {1e-3, 0.2, 0.999, 1.0, 1.001, 3.0, 40.0}) {
    EXPECT_NEAR(duration_from_virtual(virtual_from_duration(duration)), duration,
                1e-12 * duration);
  }
  for (double tau : {-5.0, -0.5, 0.0, 0.5, 5.0}) {
    EXPECT_NEAR(virtual_from_duration(duration_from_virtual(tau)), tau, 1e-10);
  }
  EXPECT_THROW(virtual_from_duration(0.0), std::invalid_argument);
  EXPECT_THROW(virtual_from_duration(-1.0), std::invalid_argument);
  EXPECT_THROW(virtual_from_duration(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
