// TrajectoryFile <-> msg::Trajectory, field for field.
#include <gtest/gtest.h>

#include "autotrans/trajectory_message/trajectory_message.hpp"

#include <cstdint>
#include <stdexcept>

namespace autotrans::trajectory_message {
namespace {

using planner::PayloadTrajectory;
using planner::PolynomialPiece;
using planner::TrajectoryFile;

TEST(TrajectoryMessage, RoundTripIsExact) {
  std::vector<PolynomialPiece> pieces(2);
  for (int i = 0; i < 2; ++i) {
    pieces[i].duration = 0.5 + i;
    pieces[i].coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Random(3, 8);
  }
  TrajectoryFile file;
  file.scenario = "room";
  file.backend = "lbfgs";
  file.trajectory = PayloadTrajectory(pieces);
  file.yaw.value = 0.25;
  file.stats = {{"time_ms.total", 12.5}, {"time_ms.frontend", 2.5}, {"iterations", 42}, {"cost", 3.75}};
  const msg::Trajectory sample = to_message(file, 123456789);
  EXPECT_EQ(sample.start_time_ns(), 123456789);
  EXPECT_EQ(sample.status(), msg::PLAN_OK);
  ASSERT_EQ(sample.pieces().size(), 2u);
  EXPECT_EQ(sample.pieces()[1].degree(), 7);
  ASSERT_EQ(sample.pieces()[1].coeffs().size(), 24u);
  EXPECT_EQ(sample.pieces()[1].coeffs()[8 + 3], pieces[1].coefficients(1, 3));  // axis y, t^3
  EXPECT_EQ(sample.time_total_ms(), 12.5);
  EXPECT_EQ(sample.time_backend_ms(), 0.0);
  EXPECT_EQ(sample.iterations(), 42u);
  EXPECT_EQ(sample.yaw_value(), 0.25);
  const PayloadTrajectory back = from_message(sample);
  ASSERT_EQ(back.pieces().size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(back.pieces()[i].duration, pieces[i].duration);
    EXPECT_EQ(back.pieces()[i].coefficients, pieces[i].coefficients);
  }
}

// Found by tests/fuzz (fuzz_trajectory_json): a file's stats.iterations beyond the range of
// uint32 was cast to it (undefined behaviour; garbage on x86). It saturates.
TEST(TrajectoryMessage, IterationsOutsideTheRangeOfTheFieldSaturate) {
  TrajectoryFile file;
  file.status = "failed";
  file.stats = {{"iterations", 1e20}};
  EXPECT_EQ(to_message(file, 0).iterations(), UINT32_MAX);
  file.stats = {{"iterations", -5.0}};
  EXPECT_EQ(to_message(file, 0).iterations(), 0u);
  file.stats = {{"iterations", 143.0}};
  EXPECT_EQ(to_message(file, 0).iterations(), 143u);
}

TEST(TrajectoryMessage, WrongCoefficientCountIsRefused) {
  msg::Trajectory sample;
  msg::TrajectoryPiece piece;
  piece.duration(1.0);
  piece.degree(7);
  piece.coeffs(std::vector<double>(23, 0.0));  // 3 x 8 = 24 expected
  sample.pieces().push_back(piece);
  EXPECT_THROW(from_message(sample), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::trajectory_message
