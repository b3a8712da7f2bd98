// A time-series panel for the reports and benches' PNGs (OpenCV): curves over a
// shared time axis, with value and time ticks, a caption with the unit, and a legend.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace autotrans::cli {

struct Curve {
  std::string label;
  cv::Scalar colour;
  std::vector<cv::Point2d> points;  // (t, value)
};

// Draws `curves` into `area` of `image` over t in [t0, t1]; the value axis spans the
// curves' range with 5 % padding.
void draw_series(cv::Mat& image, const cv::Rect& area, const std::string& title, const std::string& unit,
                 const std::vector<Curve>& curves, double t0, double t1);

}  // namespace autotrans::cli
