#include "distance_transform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autotrans::planner {

EnvelopeWorkspace::EnvelopeWorkspace(int length)
    : apex(static_cast<std::size_t>(length)),
      apex_height(static_cast<std::size_t>(length)),
      boundary_numerator(static_cast<std::size_t>(length)),
      boundary_denominator(static_cast<std::size_t>(length)) {}

void squared_distance_1d(float* values, int n, std::size_t stride, EnvelopeWorkspace& workspace, float cap) {
  int* apex = workspace.apex.data();
  double* apex_height = workspace.apex_height.data();
  double* numerator = workspace.boundary_numerator.data();
  double* denominator = workspace.boundary_denominator.data();
  int top = -1;          // index of the last parabola on the envelope
  int rooted = 0;        // samples below the cap
  float largest = 0.0f;  // of the rooted samples
  for (int q = 0; q < n; ++q) {
    const float f = values[static_cast<std::size_t>(q) * stride];
    if (!(f < cap)) continue;
    ++rooted;
    largest = std::max(largest, f);
    const double height_q = static_cast<double>(f) + static_cast<double>(q) * q;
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
  // Nothing rooted, or every sample rooted with a value <= 1: then d = f (any other
  // parabola is at least 1 higher at p), so leave the samples.
  if (top < 0 || (rooted == n && largest <= 1.0f)) return;
  // Parabola k is lowest for integer p in [first_k, first_{k+1}), first_k = ceil(boundary_k).
  int first = 0;
  for (int k = 0; k <= top; ++k) {
    int end = n;
    if (k < top) {
      double next = std::ceil(numerator[k + 1] / denominator[k + 1]);
      // Exact ceiling of the fraction (the division may round across an integer).
      if ((next - 1.0) * denominator[k + 1] >= numerator[k + 1]) next -= 1.0;
      if (next * denominator[k + 1] < numerator[k + 1]) next += 1.0;
      end = static_cast<int>(std::clamp(next, 0.0, static_cast<double>(n)));
    }
    for (int p = first; p < end; ++p) {
      // (p - a)^2 + f(a) = p (p - 2 a) + (f(a) + a^2).
      values[static_cast<std::size_t>(p) * stride] =
          static_cast<float>(static_cast<double>(p) * (p - 2 * apex[k]) + apex_height[k]);
    }
    first = std::max(first, end);
  }
}

void squared_distance_transform(const std::vector<std::uint8_t>& flags, bool sites_nonzero,
                                const std::array<int, 3>& size, std::vector<float>& out, float cap) {
  const int nx = size[0], ny = size[1], nz = size[2];
  const std::size_t stride_y = static_cast<std::size_t>(nx);
  const std::size_t stride_z = stride_y * static_cast<std::size_t>(ny);
  out.resize(stride_z * static_cast<std::size_t>(nz));

  // Along x the input is binary, so two scans give the distance to the nearest site
  // of the row directly (Rosenfeld & Pfaltz); it is squared for the parabola passes.
  for (std::size_t row = 0; row < stride_z * static_cast<std::size_t>(nz); row += stride_y) {
    const std::uint8_t* flag = flags.data() + row;
    float* distance = out.data() + row;
    int last_site = -1;
    for (int i = 0; i < nx; ++i) {
      if ((flag[i] != 0) == sites_nonzero) last_site = i;
      distance[i] = last_site < 0 ? kNoSite : static_cast<float>(i - last_site);
    }
    if (last_site < 0) continue;  // no site in the row: all kNoSite
    int next_site = -1;
    for (int i = nx - 1; i >= 0; --i) {
      if ((flag[i] != 0) == sites_nonzero) next_site = i;
      const float ahead = next_site < 0 ? kNoSite : static_cast<float>(next_site - i);
      const float nearest = std::min(distance[i], ahead);
      distance[i] = nearest * nearest;
    }
  }

  EnvelopeWorkspace workspace(std::max({nx, ny, nz}));
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) {
      squared_distance_1d(out.data() + stride_z * static_cast<std::size_t>(k) + static_cast<std::size_t>(i), ny,
                          stride_y, workspace, cap);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      squared_distance_1d(out.data() + stride_y * static_cast<std::size_t>(j) + static_cast<std::size_t>(i), nz,
                          stride_z, workspace, cap);
    }
  }
}

}  // namespace autotrans::planner
