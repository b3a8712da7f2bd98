#include "plot_series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace autotrans::cli {

void draw_series(cv::Mat& image, const cv::Rect& area, const std::string& title, const std::string& unit,
                 const std::vector<Curve>& curves, double t0, double t1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& curve : curves)
    for (const auto& p : curve.points) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  const double pad = 0.05 * (hi - lo);
  lo -= pad, hi += pad;
  const int left = area.x + 60, right = area.x + area.width - 10, top = area.y + 22, bottom = area.y + area.height - 22;
  auto px = [&](double t, double v) {
    return cv::Point(static_cast<int>(left + (t - t0) / std::max(t1 - t0, 1e-9) * (right - left)),
                     static_cast<int>(bottom - (v - lo) / (hi - lo) * (bottom - top)));
  };
  cv::rectangle(image, cv::Point(left, top), cv::Point(right, bottom), cv::Scalar(0, 0, 0), 1);
  const std::string caption = title + " [" + unit + "]";
  int baseline = 0;
  const int caption_width = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
  cv::putText(image, caption, cv::Point(left, area.y + 15), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4.0;
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f", v);
    const cv::Point at = px(t0, v);
    cv::line(image, cv::Point(left - 4, at.y), cv::Point(right, at.y), cv::Scalar(225, 225, 225), 1);
    cv::putText(image, text, cv::Point(area.x + 4, at.y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(60, 60, 60), 1,
                cv::LINE_AA);
  }
  const double tick = std::max(1.0, std::round((t1 - t0) / 10.0));
  for (double t = std::ceil(t0 / tick) * tick; t <= t1; t += tick) {
    const cv::Point at = px(t, lo);
    cv::line(image, cv::Point(at.x, bottom), cv::Point(at.x, bottom + 4), cv::Scalar(0, 0, 0), 1);
    char text[32];
    std::snprintf(text, sizeof(text), "%g", t);
    cv::putText(image, text, cv::Point(at.x - 6, bottom + 16), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(60, 60, 60),
                1, cv::LINE_AA);
  }
  int legend_x = left + caption_width + 40;
  for (const auto& curve : curves) {
    for (size_t k = 1; k < curve.points.size(); ++k)
      cv::line(image, px(curve.points[k - 1].x, curve.points[k - 1].y), px(curve.points[k].x, curve.points[k].y),
               curve.colour, 1, cv::LINE_AA);
    cv::line(image, cv::Point(legend_x, area.y + 11), cv::Point(legend_x + 20, area.y + 11), curve.colour, 2);
    cv::putText(image, curve.label, cv::Point(legend_x + 24, area.y + 15), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    legend_x += 40 + cv::getTextSize(curve.label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline).width;
  }
}

}  // namespace autotrans::cli
