// The L-BFGS adapter: it minimises, hands back the final point, counts iterations, and a
// stop function ends the solve.
#include <gtest/gtest.h>

#include <vector>

#include "planning/lbfgs_adapter.h"

namespace vigo {
namespace {

// sum_i (i + 1) (x_i - i)^2: minimum at x_i = i.
double bowl(const double* x, double* g, int n) {
  double f = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = x[i] - i;
    f += (i + 1) * d * d;
    g[i] = 2.0 * (i + 1) * d;
  }
  return f;
}

TEST(LbfgsAdapter, MinimisesAndHandsBackThePoint) {
  std::vector<double> x(5, 10.0);
  LbfgsParams p;
  p.memory = 8;
  p.epsilon = 1e-8;
  p.max_iterations = 200;
  const LbfgsResult r = minimizeLbfgs(
      &x, [](const double* v, double* g) { return bowl(v, g, 5); }, p);
  EXPECT_TRUE(r.usable()) << r.status;
  EXPECT_FALSE(r.stopped);
  EXPECT_GT(r.iterations, 0);
  EXPECT_NEAR(r.cost, 0.0, 1e-10);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(x[static_cast<std::size_t>(i)], i, 1e-5);
}

TEST(LbfgsAdapter, StopEndsTheSolveAfterThatIteration) {
  std::vector<double> x(5, 10.0);
  LbfgsParams p;
  p.epsilon = 1e-12;
  int calls = 0;
  const LbfgsResult r = minimizeLbfgs(
      &x, [](const double* v, double* g) { return bowl(v, g, 5); }, p,
      [&](int k) {
        ++calls;
        return k >= 2;
      });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.status, 1);  // liblbfgs passes the callback's answer through
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(calls, 2);
  std::vector<double> g(5);
  EXPECT_LT(bowl(x.data(), g.data(), 5), 830.0);  // it moved from the start (cost 830)
}

TEST(LbfgsAdapter, AnEmptyProblemIsAnError) {
  std::vector<double> x;
  const LbfgsResult r = minimizeLbfgs(&x, [](const double*, double*) { return 0.0; }, {});
  EXPECT_FALSE(r.usable());
}

}  // namespace
}  // namespace vigo
