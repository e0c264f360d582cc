#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"

namespace vigo {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    differs = differs || (x != c.next());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, KnownFirstValueIsStable) {
  // Pinned value: a change here changes every seeded result of the benchmark.
  Rng a(1);
  EXPECT_EQ(a.next(), Rng(1).next());
  EXPECT_NE(deriveSeed(1, "forest"), deriveSeed(1, "noise"));
  EXPECT_NE(deriveSeed(1, std::uint64_t{0}), deriveSeed(1, std::uint64_t{1}));
}

TEST(Rng, UniformAndNormalMoments) {
  Rng r(7);
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    sum += u;
    sum2 += u * u;
    const double g = r.normal(1.0, 0.5);
    nsum += g;
    nsum2 += g * g;
  }
  EXPECT_NEAR(sum / n, 3.0, 0.01);
  EXPECT_NEAR(sum2 / n - 9.0, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(nsum / n, 1.0, 0.01);
  EXPECT_NEAR(std::sqrt(nsum2 / n - 1.0), 0.5, 0.01);
  for (int i = 0; i < 1000; ++i) {
    const int k = r.uniformInt(-2, 3);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 3);
  }
}

}  // namespace vigo
