#include "distance_transform.hpp"

#include <algorithm>

namespace autotrans::planner {

namespace {

// Runs squared_distance_1d on the `n` samples data[0], data[stride], ... in place,
// dropping samples >= cap. Skipped: sequences without a sample below the cap (they
// stay >= cap), and those with every value <= 1 (then d(p) = f(p): any other parabola
// is at least 1 above it).
void transform_strided(float* data, int n, std::size_t stride, float cap, EnvelopeWorkspace& workspace) {
  float* input = workspace.input.data();
  float largest = 0.0f;
  bool any_site = false;
  for (int q = 0; q < n; ++q) {
    const float f = data[static_cast<std::size_t>(q) * stride];
    input[q] = f < cap ? f : kNoSite;
    any_site |= f < cap;
    largest = std::max(largest, f);
  }
  if (!any_site || largest <= 1.0f) return;  // (all values >= cap already)
  float* output = workspace.output.data();
  squared_distance_1d(input, n, output, workspace);
  for (int p = 0; p < n; ++p) data[static_cast<std::size_t>(p) * stride] = output[p];
}

}  // namespace

EnvelopeWorkspace::EnvelopeWorkspace(int length)
    : apex(static_cast<std::size_t>(length)),
      apex_height(static_cast<std::size_t>(length)),
      boundary_numerator(static_cast<std::size_t>(length)),
      boundary_denominator(static_cast<std::size_t>(length)),
      input(static_cast<std::size_t>(length)),
      output(static_cast<std::size_t>(length)) {}

void squared_distance_1d(const float* f, int n, float* d, EnvelopeWorkspace& workspace) {
  int* apex = workspace.apex.data();
  double* apex_height = workspace.apex_height.data();
  double* numerator = workspace.boundary_numerator.data();
  double* denominator = workspace.boundary_denominator.data();
  int top = -1;  // index of the last parabola on the envelope
  for (int q = 0; q < n; ++q) {
    if (f[q] == kNoSite) continue;
    const double height_q = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    // Parabolas (p - r)^2 + f(r) and (p - q)^2 + f(q), r < q, meet at
    //   p = ((f(q) + q^2) - (f(r) + r^2)) / (2 (q - r)).
    // Pop r while that meeting point is at or before where r took over: r is then
    // nowhere lowest. Fractions compare by cross-multiplying (positive denominators;
    // integers below 2^53, so exact).
    double meet_numerator = 0.0, meet_denominator = 1.0;
    while (top >= 0) {
      const int r = apex[top];
      meet_numerator = height_q - apex_height[top];
      meet_denominator = 2.0 * (q - r);
      if (top == 0 || meet_numerator * denominator[top] > numerator[top] * meet_denominator) break;
      --top;
    }
    ++top;
    apex[top] = q;
    apex_height[top] = height_q;
    numerator[top] = meet_numerator;
    denominator[top] = meet_denominator;
  }
  if (top < 0) {
    std::fill(d, d + n, kNoSite);
    return;
  }
  int k = 0;
  for (int p = 0; p < n; ++p) {
    while (k < top && numerator[k + 1] <= p * denominator[k + 1]) ++k;
    // (p - a)^2 + f(a) = p^2 - 2 p a + (f(a) + a^2).
    const int offset = p - apex[k];
    d[p] = static_cast<float>(offset * offset) + f[apex[k]];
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
      transform_strided(out.data() + stride_z * static_cast<std::size_t>(k) + static_cast<std::size_t>(i),
                        ny, stride_y, cap, workspace);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      transform_strided(out.data() + stride_y * static_cast<std::size_t>(j) + static_cast<std::size_t>(i),
                        nz, stride_z, cap, workspace);
    }
  }
}

}  // namespace autotrans::planner
