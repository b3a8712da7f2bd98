#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "autotrans/planner/trajectory_plot.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

TEST(TrajectoryPlot, DrawsObstaclesWhereTheyAreAndThePathInSpeedColours) {
  scenario::Scenario s;
  s.name = "plot";
  s.bounds = {Vector3d(0, 0, 0), Vector3d(10, 5, 3)};
  s.start = {Vector3d(1, 1, 1), 0};
  s.goal = {Vector3d(9, 1, 1), 0};
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(4, 3, 0), Vector3d(6, 4, 2)});
  // A beam above the path (z 2.2..2.8; the quadrotor's top is at 1.85).
  s.obstacles.push_back(scenario::AxisAlignedBox{Vector3d(7, 0.5, 2.2), Vector3d(7.5, 1.5, 2.8)});
  const scenario::World world(s);
  // A straight slow line along y = 1, z = 1 (constant speed 0.5 m/s: blue end).
  PolynomialPiece piece;
  piece.duration = 16.0;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 8);
  piece.coefficients.col(0) = s.start.payload;
  piece.coefficients(0, 1) = 0.5;
  const std::string path = ::testing::TempDir() + "/plot.png";
  PlotOptions options(vehicle::default_vehicle());
  options.body_snapshots = 0;
  plot_trajectory(world, PayloadTrajectory({piece}), path, options);
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  // 40 px/m: the top view is 400 x 200, the side view beside it after a 20 px gap.
  EXPECT_EQ(image.cols, 2 * 400 + 20);
  EXPECT_EQ(image.rows, 200);
  // Top view: box centre (5, 3.5) -> pixel (200, (5 - 3.5) * 40 = 60): obstacle grey.
  EXPECT_EQ(image.at<cv::Vec3b>(60, 200), cv::Vec3b(90, 90, 90));
  // Free space (2, 2.5): white.
  EXPECT_EQ(image.at<cv::Vec3b>(100, 80), cv::Vec3b(255, 255, 255));
  // The path at x = 3, y = 1 -> pixel (120, 160): slow, so mostly blue.
  const cv::Vec3b path_pixel = image.at<cv::Vec3b>(160, 120);
  EXPECT_GT(path_pixel[0], 200);
  EXPECT_LT(path_pixel[2], 100);
  // Only the band the body sweeps is projected: from above z in [0.88, 1.85], so the
  // beam overhead (x 7..7.5, y 0.5..1.5) is not drawn at (7.25, 1.4) -> pixel (290, 144).
  EXPECT_EQ(image.at<cv::Vec3b>(144, 290), cv::Vec3b(255, 255, 255));
  // From the side y in [0.82, 1.18]: the beam is (x 7.25, z 2.5 -> pixel (420 + 290, 20)),
  // the box at y 3..4 is not (x 5, z 0.5 -> pixel (420 + 200, 100)).
  EXPECT_EQ(image.at<cv::Vec3b>(20, 420 + 290), cv::Vec3b(90, 90, 90));
  EXPECT_EQ(image.at<cv::Vec3b>(100, 420 + 200), cv::Vec3b(255, 255, 255));
}

TEST(TrajectoryPlot, AnUnwritablePathIsAnError) {
  scenario::Scenario s;
  s.name = "plot";
  s.bounds = {Vector3d(0, 0, 0), Vector3d(2, 2, 2)};
  s.start = {Vector3d(1, 1, 1), 0};
  s.goal = {Vector3d(1, 1, 1), 0};
  EXPECT_THROW(plot_trajectory(scenario::World(s), PayloadTrajectory(), "/nonexistent-dir/p.png",
                               PlotOptions(vehicle::default_vehicle())),
               std::runtime_error);
}

}  // namespace
}  // namespace autotrans::planner
