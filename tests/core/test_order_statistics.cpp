// twoOrderStatistics gives exactly the values std::nth_element leaves at the two ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/order_statistics.h"
#include "core/rng.h"

namespace vigo {

namespace {
void expectAsSorted(std::vector<double> a, std::size_t lo, std::size_t hi) {
  std::vector<double> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  double lo_v = 0.0, hi_v = 0.0;
  twoOrderStatistics(a, lo, hi, lo_v, hi_v);
  EXPECT_EQ(lo_v, sorted[lo]) << "n " << a.size() << " rank " << lo;
  EXPECT_EQ(hi_v, sorted[hi]) << "n " << a.size() << " rank " << hi;
}
}  // namespace

TEST(OrderStatistics, TheTwoRanksAreTheSortedSamplesValues) {
  Rng rng(4);
  for (const std::size_t n : {1u, 2u, 20u, 255u, 256u, 1000u, 5000u, 40000u}) {
    // Spread values, a narrow cluster with far outliers (most of it in few buckets), many
    // repeats, and values that differ in the last bits only.
    std::vector<double> spread(n), clustered(n), repeats(n), close(n);
    for (std::size_t i = 0; i < n; ++i) {
      spread[i] = rng.uniform(-5.0, 5.0);
      clustered[i] = i % 97 == 0 ? rng.uniform(-1e6, 1e6) : 3.2 + 1e-3 * rng.uniform01();
      repeats[i] = static_cast<double>(rng.uniformInt(0, 3));
      close[i] = 1.5 + rng.uniformInt(0, 7) * std::numeric_limits<double>::epsilon();
    }
    for (const auto* a : {&spread, &clustered, &repeats, &close}) {
      for (const double t : {0.0, 0.05, 0.25, 0.5}) {
        const auto rank = [n](double q) {
          return std::min(n - 1, static_cast<std::size_t>(q * (n - 1) + 0.5));
        };
        expectAsSorted(*a, rank(t), rank(1.0 - t));
      }
    }
  }
}

TEST(OrderStatistics, SamplesThatAreNotFiniteStillGiveTheSortedValues) {
  std::vector<double> a(1000);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<double>((i * 7919) % 1000);
  a[3] = std::numeric_limits<double>::infinity();
  a[9] = -std::numeric_limits<double>::infinity();
  expectAsSorted(a, 50, 949);
  std::vector<double> huge = {std::numeric_limits<double>::max(),
                              -std::numeric_limits<double>::max()};
  huge.resize(600, 0.0);
  expectAsSorted(huge, 0, 599);
  expectAsSorted(huge, 1, 598);
}

}  // namespace vigo
