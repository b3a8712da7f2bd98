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
  explicit EnvelopeWorkspace(int length);
  std::vector<int> apex;
  std::vector<double> apex_height;
  std::vector<double> boundary_numerator;
  std::vector<double> boundary_denominator;  // > 0
  std::vector<float> input;   // a gathered strided sequence
  std::vector<float> output;
};

// d(p) = min_q ((p - q)^2 + f(q)), p, q = 0 .. n-1: the lower envelope of the
// parabolas rooted at (q, f(q)); f(q) = kNoSite contributes none. Writes kNoSite
// everywhere when no f(q) is finite. f must hold integers (or kNoSite) below 2^24;
// f and d must not overlap. O(n), no division.
void squared_distance_1d(const float* f, int n, float* d, EnvelopeWorkspace& workspace);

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

}  // namespace autotrans::planner
