#include "autotrans/planner/trajectory_plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <unistd.h>

namespace autotrans::planner {

namespace {

using Eigen::Vector3d;

// One view: world axes (horizontal, vertical) onto a pixel rectangle.
struct View {
  int horizontal_axis, vertical_axis, depth_axis;
  double lo_h, lo_v, hi_h, hi_v, scale;
  int x0, width, height;  // placement in the picture
  cv::Point pixel(const Vector3d& p) const {
    const double u = (p[horizontal_axis] - lo_h) * scale;
    const double v = (hi_v - p[vertical_axis]) * scale;
    return {x0 + static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
  }
};

// Blue (0) .. green .. red (1), BGR.
cv::Scalar speed_colour(double fraction) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double r = std::clamp(2.0 * fraction, 0.0, 1.0), b = std::clamp(2.0 - 2.0 * fraction, 0.0, 1.0);
  const double g = 1.0 - std::abs(2.0 * fraction - 1.0);
  return cv::Scalar(255 * b, 200 * g, 255 * r);
}

// depth_lo/depth_hi: the band along the view's depth axis that is projected.
void draw_obstacles(cv::Mat& image, const scenario::World& world, const View& view, double depth_lo,
                    double depth_hi) {
  const scenario::Bounds& bounds = world.scenario().bounds;
  // A hair inside the bounds, so the bounds themselves do not count as met.
  const double inset = 1e-6;
  depth_lo = std::max(depth_lo, bounds.min[view.depth_axis] + inset);
  depth_hi = std::min(depth_hi, bounds.max[view.depth_axis] - inset);
  for (int row = 0; row < view.height; ++row) {
    for (int column = 0; column < view.width; ++column) {
      Vector3d a, b;
      a[view.horizontal_axis] = b[view.horizontal_axis] = view.lo_h + (column + 0.5) / view.scale;
      a[view.vertical_axis] = b[view.vertical_axis] = view.hi_v - (row + 0.5) / view.scale;
      a[view.depth_axis] = depth_lo;
      b[view.depth_axis] = depth_hi;
      if (world.segment_clearance(a, b) <= 0.0) {
        image.at<cv::Vec3b>(row, view.x0 + column) = cv::Vec3b(90, 90, 90);
      }
    }
  }
  cv::rectangle(image, cv::Point(view.x0, 0), cv::Point(view.x0 + view.width - 1, view.height - 1),
                cv::Scalar(0, 0, 0), 1);
}

Vector3d quadrotor_position(const PayloadTrajectory& trajectory, double t, const PlotOptions& options) {
  const Vector3d lift = trajectory.derivative(t, 2) + options.gravity * Vector3d::UnitZ();
  return trajectory.position(t) + options.cable_length * lift / lift.norm();
}

void draw_paths(cv::Mat& image, const PayloadTrajectory& trajectory, const View& view, const PlotOptions& options) {
  if (trajectory.empty()) return;
  const double duration = trajectory.duration();
  const int samples = std::max(200, static_cast<int>(duration * 200));
  for (int k = 0; k < samples; ++k) {
    const double t0 = duration * k / samples, t1 = duration * (k + 1) / samples;
    cv::line(image, view.pixel(quadrotor_position(trajectory, t0, options)),
             view.pixel(quadrotor_position(trajectory, t1, options)), cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  }
  for (int k = 0; k < samples; ++k) {
    const double t0 = duration * k / samples, t1 = duration * (k + 1) / samples;
    const double speed = trajectory.derivative(0.5 * (t0 + t1), 1).norm();
    cv::line(image, view.pixel(trajectory.position(t0)), view.pixel(trajectory.position(t1)),
             speed_colour(speed / options.v_max), 2, cv::LINE_AA);
  }
  for (int k = 0; k < options.body_snapshots; ++k) {
    const double t = options.body_snapshots == 1 ? 0.0 : duration * k / (options.body_snapshots - 1);
    const Vector3d payload = trajectory.position(t), quadrotor = quadrotor_position(trajectory, t, options);
    cv::line(image, view.pixel(payload), view.pixel(quadrotor), cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    cv::circle(image, view.pixel(payload), static_cast<int>(std::lround(options.payload_radius * view.scale)),
               cv::Scalar(0, 120, 255), 1, cv::LINE_AA);
    cv::circle(image, view.pixel(quadrotor), static_cast<int>(std::lround(options.quadrotor_radius * view.scale)),
               cv::Scalar(200, 60, 0), 1, cv::LINE_AA);
  }
}

}  // namespace

void plot_trajectory(const scenario::World& world, const PayloadTrajectory& trajectory, const std::string& png_path,
                     const PlotOptions& options) {
  const scenario::Bounds& bounds = world.scenario().bounds;
  const Vector3d extent = bounds.max - bounds.min;
  constexpr int kGap = 20;
  // Top view is x by y, side view x by z; both share the scale.
  double scale = options.pixels_per_metre;
  if ((2.0 * extent.x()) * scale + kGap > options.max_width) scale = (options.max_width - kGap) / (2.0 * extent.x());
  const int width = std::max(1, static_cast<int>(std::ceil(extent.x() * scale)));
  const int height_top = std::max(1, static_cast<int>(std::ceil(extent.y() * scale)));
  const int height_side = std::max(1, static_cast<int>(std::ceil(extent.z() * scale)));
  const View top{0, 1, 2, bounds.min.x(), bounds.min.y(), bounds.max.x(), bounds.max.y(), scale, 0, width, height_top};
  const View side{0, 2, 1, bounds.min.x(), bounds.min.z(), bounds.max.x(), bounds.max.z(), scale,
                  width + kGap, width, height_side};
  cv::Mat image(std::max(height_top, height_side), 2 * width + kGap, CV_8UC3, cv::Scalar(255, 255, 255));
  // Project only the band the body sweeps (so a doorway under a lintel shows as
  // open from above); the whole volume when there is no trajectory.
  Vector3d sweep_lo = bounds.min, sweep_hi = bounds.max;
  if (!trajectory.empty()) {
    sweep_lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
    sweep_hi = -sweep_lo;
    const double radius = std::max(options.payload_radius, options.quadrotor_radius);
    for (int k = 0; k <= 400; ++k) {
      const double t = trajectory.duration() * k / 400.0;
      for (const Vector3d& p : {trajectory.position(t), quadrotor_position(trajectory, t, options)}) {
        sweep_lo = sweep_lo.cwiseMin(p - Vector3d::Constant(radius));
        sweep_hi = sweep_hi.cwiseMax(p + Vector3d::Constant(radius));
      }
    }
  }
  for (const View* view : {&top, &side}) {
    draw_obstacles(image, world, *view, sweep_lo[view->depth_axis], sweep_hi[view->depth_axis]);
    draw_paths(image, trajectory, *view, options);
    const scenario::Scenario& problem = world.scenario();
    cv::drawMarker(image, view->pixel(problem.start.payload), cv::Scalar(0, 160, 0), cv::MARKER_CROSS, 14, 2);
    cv::drawMarker(image, view->pixel(problem.goal.payload), cv::Scalar(0, 0, 200), cv::MARKER_TILTED_CROSS, 14, 2);
  }
  cv::putText(image, "top (x, y)", cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
  cv::putText(image, "side (x, z)", cv::Point(width + kGap + 6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1);

  const std::string temporary = png_path + ".tmp." + std::to_string(::getpid()) + ".png";
  bool written = false;
  try {
    written = cv::imwrite(temporary, image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written || std::rename(temporary.c_str(), png_path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(png_path + ": cannot write the picture");
  }
}

}  // namespace autotrans::planner
