// The squared distance transform equals brute-force minima exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "autotrans/planner/distance_transform.hpp"

namespace autotrans::planner {
namespace {

// min_q ((p - q)^2 + f(q)) over the f(q) below cap.
float brute_force_1d(const std::vector<float>& f, int n, int p, float cap) {
  float best = kNoSite;
  for (int q = 0; q < n; ++q) {
    if (f[q] < cap) best = std::min(best, static_cast<float>((p - q) * (p - q)) + f[q]);
  }
  return best;
}

TEST(SquaredDistance1d, EqualsBruteForceOnRandomSampledFunctions) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> length(1, 60), height(0, 400), stride(1, 3);
  std::bernoulli_distribution missing(0.4), small(0.5);
  EnvelopeWorkspace workspace(60);
  std::vector<float> f(60), d(180);
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = length(rng);
    const std::size_t step = static_cast<std::size_t>(stride(rng));
    // Half the trials with values 0/1 only (the unchanged case), half with a cap.
    const bool binary = trial % 4 == 0;
    const float cap = trial % 2 == 1 ? static_cast<float>(height(rng)) : kNoSite;
    for (int q = 0; q < n; ++q) {
      f[q] = missing(rng) ? kNoSite : binary ? (small(rng) ? 0.0f : 1.0f) : static_cast<float>(height(rng));
      d[q * step] = f[q];
    }
    squared_distance_1d(d.data(), n, step, workspace, cap);
    for (int p = 0; p < n; ++p) {
      const float expected = brute_force_1d(f, n, p, cap);
      if (expected < cap) {
        ASSERT_EQ(d[p * step], expected) << "trial " << trial << " p " << p;
      } else {
        ASSERT_GE(d[p * step], cap) << "trial " << trial << " p " << p;
      }
    }
  }
}

TEST(SquaredDistance1d, NoSiteLeavesTheSamples) {
  EnvelopeWorkspace workspace(5);
  std::vector<float> d(5, kNoSite);
  squared_distance_1d(d.data(), 5, 1, workspace);
  for (float value : d) EXPECT_EQ(value, kNoSite);
}

TEST(SquaredDistanceTransform, EqualsBruteForceOnRandomGrids) {
  std::mt19937 rng(11);
  const std::array<std::array<int, 3>, 6> sizes{{{7, 5, 9}, {1, 1, 13}, {12, 1, 3}, {16, 16, 16}, {2, 9, 1}, {1, 1, 1}}};
  for (const auto& size : sizes) {
    for (double density : {0.002, 0.05, 0.5, 0.97}) {
      std::bernoulli_distribution occupied(density);
      std::vector<std::uint8_t> flags(static_cast<std::size_t>(size[0] * size[1] * size[2]));
      for (auto& flag : flags) flag = occupied(rng) ? 1 : 0;
      for (bool sites_nonzero : {true, false}) {
        std::vector<float> out, capped;
        squared_distance_transform(flags, sites_nonzero, size, out);
        squared_distance_transform(flags, sites_nonzero, size, capped, 10.0f);
        ASSERT_EQ(out.size(), flags.size());
        const auto at = [&](int i, int j, int k) { return i + size[0] * (j + size[1] * k); };
        for (int k = 0; k < size[2]; ++k)
          for (int j = 0; j < size[1]; ++j)
            for (int i = 0; i < size[0]; ++i) {
              float expected = kNoSite;
              for (int c = 0; c < size[2]; ++c)
                for (int b = 0; b < size[1]; ++b)
                  for (int a = 0; a < size[0]; ++a) {
                    if ((flags[at(a, b, c)] != 0) != sites_nonzero) continue;
                    expected = std::min(expected, static_cast<float>((a - i) * (a - i) + (b - j) * (b - j) +
                                                                     (c - k) * (c - k)));
                  }
              ASSERT_EQ(out[at(i, j, k)], expected)
                  << size[0] << "x" << size[1] << "x" << size[2] << " density " << density << " at " << i
                  << "," << j << "," << k;
              // Capped: exact below the cap, at or above it otherwise.
              if (expected < 10.0f) {
                ASSERT_EQ(capped[at(i, j, k)], expected);
              } else {
                ASSERT_GE(capped[at(i, j, k)], 10.0f);
              }
            }
      }
    }
  }
}

}  // namespace
}  // namespace autotrans::planner
