// The squared distance transform equals brute-force minima exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "distance_transform.hpp"

namespace autotrans::planner {
namespace {

TEST(SquaredDistance1d, EqualsBruteForceOnRandomSampledFunctions) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> length(1, 60), height(0, 400);
  std::bernoulli_distribution missing(0.4);
  EnvelopeWorkspace workspace(60);
  std::vector<float> f(60), d(60);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = length(rng);
    for (int q = 0; q < n; ++q) f[q] = missing(rng) ? kNoSite : static_cast<float>(height(rng));
    squared_distance_1d(f.data(), n, d.data(), workspace);
    for (int p = 0; p < n; ++p) {
      float expected = kNoSite;
      for (int q = 0; q < n; ++q) expected = std::min(expected, static_cast<float>((p - q) * (p - q)) + f[q]);
      ASSERT_EQ(d[p], expected) << "trial " << trial << " p " << p;
    }
  }
}

TEST(SquaredDistance1d, NoSiteGivesNoSiteEverywhere) {
  EnvelopeWorkspace workspace(5);
  const std::vector<float> f(5, kNoSite);
  std::vector<float> d(5, 0.0f);
  squared_distance_1d(f.data(), 5, d.data(), workspace);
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
        std::vector<float> out;
        squared_distance_transform(flags, sites_nonzero, size, out);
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
            }
      }
    }
  }
}

}  // namespace
}  // namespace autotrans::planner
