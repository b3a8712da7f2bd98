#include "autotrans/planner/distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autotrans::planner {

EnvelopeWorkspace::EnvelopeWorkspace(int length) { reserve(length); }

void EnvelopeWorkspace::reserve(int length) {
  const auto n = static_cast<std::size_t>(std::max(length, 0));
  if (apex.size() >= n) return;
  apex.resize(n);
  apex_height.resize(n);
  boundary_numerator.resize(n);
  boundary_denominator.resize(n);
}

void squared_distance_1d(float* values, int n, std::size_t stride, EnvelopeWorkspace& workspace, float cap) {
  int* apex = workspace.apex.data();
  double* apex_height = workspace.apex_height.data();
  double* numerator = workspace.boundary_numerator.data();
  double* denominator = workspace.boundary_denominator.data();
  // Sequences left as they are: nothing below the cap, or every sample below the cap
  // and <= 1 (then d = f: any other parabola is at least 1 higher at p).
  int rooted = 0;
  float largest = 0.0f;
  for (int q = 0; q < n; ++q) {
    const float f = values[static_cast<std::size_t>(q) * stride];
    rooted += f < cap;
    largest = std::max(largest, f);
  }
  if (rooted == 0 || (rooted == n && largest <= 1.0f)) return;

  // A zero inside a run of zeros roots no parabola: outside the run the run's nearer
  // end is lower, inside it the result is 0 = f, which the fill leaves in place.
  int top = -1;  // index of the last parabola on the envelope
  float before = -1.0f, f = values[0];  // f(q - 1) (-1: none), f(q)
  for (int q = 0; q < n; ++q) {
    const float after = q + 1 < n ? values[static_cast<std::size_t>(q + 1) * stride] : -1.0f;
    const float f_q = f;
    const bool interior_zero = f_q == 0.0f && before == 0.0f && after == 0.0f;
    before = f_q;
    f = after;
    if (interior_zero || !(f_q < cap)) continue;
    const double height_q = static_cast<double>(f_q) + static_cast<double>(q) * q;
    // Parabolas (p - r)^2 + f(r) and (p - q)^2 + f(q), r < q, meet at
    //   p = ((f(q) + q^2) - (f(r) + r^2)) / (2 (q - r)).
    // Pop r while that meeting point is at or before where r took over: r is then
    // nowhere lowest. Fractions compare by cross-multiplying (positive denominators;
    // integers below 2^53, so exact).
    // The first parabola's boundary is -inf (numerator -inf, denominator 1), so the
    // loop always stops at top = 0.
    double meet_numerator = -std::numeric_limits<double>::infinity(), meet_denominator = 1.0;
    while (top >= 0) {
      meet_numerator = height_q - apex_height[top];
      meet_denominator = 2.0 * (q - apex[top]);
      if (meet_numerator * denominator[top] > numerator[top] * meet_denominator) break;
      --top;
    }
    ++top;
    apex[top] = q;
    apex_height[top] = height_q;
    numerator[top] = meet_numerator;
    denominator[top] = meet_denominator;
  }
  // Parabola k is lowest for integer p in [first_k, first_{k+1}), first_k = ceil(boundary_k).
  int first = 0;
  for (int k = 0; k <= top; ++k) {
    int end = n;
    if (k < top) {
      // ceil(boundary) by truncation (no libm call), then made exact for the fraction.
      const double boundary = numerator[k + 1] / denominator[k + 1];
      const double clamped = std::clamp(boundary, -1.0, static_cast<double>(n));
      double next = static_cast<double>(static_cast<long long>(clamped));
      if (next < clamped) next += 1.0;
      if ((next - 1.0) * denominator[k + 1] >= numerator[k + 1]) next -= 1.0;
      if (next * denominator[k + 1] < numerator[k + 1]) next += 1.0;
      end = static_cast<int>(std::clamp(next, 0.0, static_cast<double>(n)));
    }
    for (int p = first; p < end; ++p) {
      float& value = values[static_cast<std::size_t>(p) * stride];
      // (p - a)^2 + f(a) = p (p - 2 a) + (f(a) + a^2); a zero stays (d <= f).
      if (value != 0.0f) value = static_cast<float>(static_cast<double>(p) * (p - 2 * apex[k]) + apex_height[k]);
    }
    first = std::max(first, end);
  }
}

void squared_distance_transform(const std::vector<std::uint8_t>& flags, bool sites_nonzero,
                                const std::array<int, 3>& size, std::vector<float>& out, float cap) {
  DistanceTransformScratch scratch;
  squared_distance_transform(flags, sites_nonzero, size, out, cap, scratch);
}

void squared_distance_transform(const std::vector<std::uint8_t>& flags, bool sites_nonzero,
                                const std::array<int, 3>& size, std::vector<float>& out, float cap,
                                DistanceTransformScratch& scratch) {
  const int nx = size[0], ny = size[1], nz = size[2];
  const std::size_t stride_y = static_cast<std::size_t>(nx);
  const std::size_t stride_z = stride_y * static_cast<std::size_t>(ny);
  out.resize(stride_z * static_cast<std::size_t>(nz));  // every value is written below

  // Along z the input is binary, so two scans give the distance to the nearest site
  // of each column directly (Rosenfeld & Pfaltz), plane by plane so that the inner
  // loops run over contiguous memory; it is squared for the parabola passes. (z first:
  // floors and ceilings are thin along z, so the later passes skip most of them.)
  const std::size_t plane = stride_z;
  std::vector<int>& last_site = scratch.column_site;
  last_site.resize(std::max(last_site.size(), plane));
  std::fill_n(last_site.begin(), plane, -1);
  for (int k = 0; k < nz; ++k) {
    const std::uint8_t* flag = flags.data() + plane * static_cast<std::size_t>(k);
    float* distance = out.data() + plane * static_cast<std::size_t>(k);
    for (std::size_t n = 0; n < plane; ++n) {
      if ((flag[n] != 0) == sites_nonzero) last_site[n] = k;
      distance[n] = last_site[n] < 0 ? kNoSite : static_cast<float>(k - last_site[n]);
    }
  }
  std::fill_n(last_site.begin(), plane, -1);  // now: the next site above
  for (int k = nz - 1; k >= 0; --k) {
    const std::uint8_t* flag = flags.data() + plane * static_cast<std::size_t>(k);
    float* distance = out.data() + plane * static_cast<std::size_t>(k);
    for (std::size_t n = 0; n < plane; ++n) {
      if ((flag[n] != 0) == sites_nonzero) last_site[n] = k;
      const float above = last_site[n] < 0 ? kNoSite : static_cast<float>(last_site[n] - k);
      const float nearest = std::min(distance[n], above);
      distance[n] = nearest * nearest;
    }
  }

  EnvelopeWorkspace& workspace = scratch.envelope;
  workspace.reserve(std::max({nx, ny, nz}));
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) {
      squared_distance_1d(out.data() + stride_z * static_cast<std::size_t>(k) + static_cast<std::size_t>(i), ny,
                          stride_y, workspace, cap);
    }
  }
  for (std::size_t row = 0; row < out.size(); row += stride_y) {
    squared_distance_1d(out.data() + row, nx, 1, workspace, cap);
  }
}

}  // namespace autotrans::planner
