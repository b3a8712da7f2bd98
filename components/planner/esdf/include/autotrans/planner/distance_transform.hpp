// Exact squared Euclidean distance transform on a voxel grid (Felzenszwalb &
// Huttenlocher, "Distance Transforms of Sampled Functions", Theory of Computing 8,
// 2012): distances between voxel centres, in voxel units, so every result is an
// integer (exact in float up to 2^24, i.e. grids up to ~2300 voxels per axis).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace autotrans::planner {

inline constexpr float kNoSite = std::numeric_limits<float>::infinity();

// Scratch space of the 1-D transform, sized for sequences up to `length` samples.
// Envelope parabola k is rooted at apex[k] (height f + apex^2 in apex_height) and is
// lowest from p = boundary_numerator[k] / boundary_denominator[k] on (k > 0); the
// boundaries stay fractions of integers so that every comparison is exact.
struct EnvelopeWorkspace {
  explicit EnvelopeWorkspace(int length = 0);
  // Grows the buffers to `length` samples if they are shorter (never shrinks them).
  void reserve(int length);
  std::vector<int> apex;
  std::vector<double> apex_height;
  std::vector<double> boundary_numerator;
  std::vector<double> boundary_denominator;  // > 0
};

// In place on the n samples f(q) = values[q * stride]:
//   d(p) = min_q ((p - q)^2 + f(q)),  p, q = 0 .. n-1,
// the lower envelope of the parabolas rooted at (q, f(q)). Samples f(q) >= cap (and
// kNoSite) root no parabola: results below cap are exact, the others come out >= cap;
// with no parabola at all the samples are left as they are. f must hold integers
// below 2^24 (or kNoSite). O(n), one division per envelope parabola.
void squared_distance_1d(float* values, int n, std::size_t stride, EnvelopeWorkspace& workspace,
                         float cap = kNoSite);

// For every voxel, the squared distance (voxel units) from its centre to the nearest
// site, or kNoSite when there is none. Sites are the voxels with a nonzero flag when
// `sites_nonzero`, else those with a zero flag. flags and out are indexed
// i + size[0] * (j + size[1] * k). Resizes `out`.
// Results below `cap` are exact; a result at or above it comes out >= cap or kNoSite
// (parabolas rooted at or above cap are dropped between passes, since they can only
// produce values >= cap): pass the square of the largest distance you need.
void squared_distance_transform(const std::vector<std::uint8_t>& flags, bool sites_nonzero,
                                const std::array<int, 3>& size, std::vector<float>& out,
                                float cap = kNoSite);

// The buffers squared_distance_transform needs besides `out`: kept by a caller that
// transforms grids again and again (the planner's ESDF rebuilds), so that a grid no
// larger than an earlier one allocates nothing and touches no fresh pages.
struct DistanceTransformScratch {
  std::vector<int> column_site;  // per (i, j) column: the last site seen along k
  EnvelopeWorkspace envelope;
};

// The same transform with the caller's scratch (grown when needed, never shrunk).
void squared_distance_transform(const std::vector<std::uint8_t>& flags, bool sites_nonzero,
                                const std::array<int, 3>& size, std::vector<float>& out, float cap,
                                DistanceTransformScratch& scratch);

}  // namespace autotrans::planner
