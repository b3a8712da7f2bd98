// A reference minimiser for the scenario tests: the minimum of g on [0, 1] by dense
// sampling (1001 points), refined four times around the best sample. A convex or
// concave g keeps its minimiser within one step of the best sample, so the final step
// is about 1e-11 in t.
#pragma once

#include <algorithm>
#include <functional>
#include <limits>

namespace autotrans::scenario::test_support {

inline double sampled_minimum(const std::function<double(double)>& g) {
  double lo = 0.0, hi = 1.0, best = std::numeric_limits<double>::infinity();
  constexpr int kSamples = 1000;
  for (int level = 0; level < 4; ++level) {
    const double step = (hi - lo) / kSamples;
    double best_t = lo, best_level = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kSamples; ++k) {
      const double t = k == kSamples ? hi : lo + step * k;
      const double value = g(t);
      if (value < best_level) {
        best_level = value;
        best_t = t;
      }
    }
    best = std::min(best, best_level);
    const double new_lo = std::max(lo, best_t - step), new_hi = std::min(hi, best_t + step);
    lo = new_lo;
    hi = new_hi;
  }
  return best;
}

}  // namespace autotrans::scenario::test_support
