// EGO-Planner cost terms (ego_costs.h): analytic gradients against central finite
// differences, in every regime of each hinge.
#include <gtest/gtest.h>

#include <functional>

#include "core/rng.h"
#include "planning/ego_costs.h"

namespace vigo {
namespace {

using CostFn = std::function<double(const ControlPoints&, ControlPoints*)>;

// Largest absolute difference between the analytic gradient and central differences,
// relative to max(1, |gradient|).
double gradientError(const CostFn& f, const ControlPoints& q) {
  ControlPoints g = ControlPoints::Zero(3, q.cols());
  f(q, &g);
  const double h = 1e-6;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < q.cols(); ++i)
    for (int d = 0; d < 3; ++d) {
      ControlPoints a = q, b = q;
      a(d, i) += h;
      b(d, i) -= h;
      const double fd = (f(a, nullptr) - f(b, nullptr)) / (2.0 * h);
      worst = std::max(worst, std::abs(fd - g(d, i)) / std::max(1.0, std::abs(fd)));
    }
  return worst;
}

ControlPoints randomPoints(int n, double dt, double speed, std::uint64_t seed) {
  Rng rng(seed);
  ControlPoints q(3, n);
  for (int i = 0; i < n; ++i)
    q.col(i) = Vec3(speed * dt * i, 0.0, 1.0) +
               Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.1));
  return q;
}

TEST(EgoCosts, SmoothnessGradientMatchesFiniteDifferences) {
  const ControlPoints q = randomPoints(14, 0.32, 1.2, 1);
  const CostFn f = [](const ControlPoints& p, ControlPoints* g) { return egoSmoothnessCost(p, g); };
  EXPECT_LT(gradientError(f, q), 1e-5);
  // Unscaled jerk differences: a straight line at constant speed costs nothing.
  ControlPoints line(3, 10);
  for (int i = 0; i < 10; ++i) line.col(i) = Vec3(0.4 * i, 0.0, 1.0);
  EXPECT_NEAR(egoSmoothnessCost(line, nullptr), 0.0, 1e-12);
}

TEST(EgoCosts, FeasibilityGradientMatchesFiniteDifferencesAndIsZeroWithinLimits) {
  const double dt = 0.32;
  // Fast and wiggly: many velocity and acceleration control points beyond the limits.
  const ControlPoints q = randomPoints(14, dt, 2.5, 2) * 1.0;
  ControlPoints wiggly = q;
  for (int i = 0; i < 14; ++i) wiggly(1, i) += (i % 2 == 0 ? 0.3 : -0.3);
  const CostFn f = [&](const ControlPoints& p, ControlPoints* g) {
    return egoFeasibilityCost(p, dt, 1.5, 2.0, g);
  };
  EXPECT_GT(f(wiggly, nullptr), 0.0);
  EXPECT_LT(gradientError(f, wiggly), 1e-5);
  ControlPoints slow(3, 10);
  for (int i = 0; i < 10; ++i) slow.col(i) = Vec3(0.3 * i, 0.0, 1.0);  // 0.94 m/s
  EXPECT_EQ(egoFeasibilityCost(slow, dt, 1.5, 2.0, nullptr), 0.0);
}

TEST(EgoCosts, CollisionGradientMatchesFiniteDifferencesInEveryRegime) {
  const ControlPoints q = randomPoints(12, 0.32, 1.2, 3);
  const double s = 0.5;
  std::vector<GuidePair> pairs;
  // d = (Q - p).v: beyond the clearance (no cost), within it (cubic), and buried (quadratic),
  // plus two pairs on one point.
  const double ds[] = {0.8, 0.3, 0.1, -0.4, -1.2};
  const Vec3 dirs[] = {Vec3(0, 1, 0), Vec3(0.6, 0.8, 0), Vec3(0, 0, 1), Vec3(-1, 0, 0),
                       Vec3(0, -1, 0)};
  for (int k = 0; k < 5; ++k) {
    GuidePair p;
    p.index = 3 + k;
    p.direction = dirs[k].normalized();
    p.point = q.col(p.index) - ds[k] * p.direction;
    pairs.push_back(p);
  }
  GuidePair extra = pairs[1];
  extra.direction = Vec3(0, -1, 0);
  extra.point = q.col(extra.index) + 0.2 * Vec3(0, 1, 0);
  pairs.push_back(extra);
  const CostFn f = [&](const ControlPoints& p, ControlPoints* g) {
    return egoCollisionCost(p, pairs, s, g);
  };
  EXPECT_LT(gradientError(f, q), 1e-5);
  // The hinge: c = s - d.
  std::vector<GuidePair> one{pairs[1]};
  EXPECT_NEAR(egoCollisionCost(q, one, s, nullptr), std::pow(0.2, 3), 1e-9);
  std::vector<GuidePair> far{pairs[0]};
  EXPECT_EQ(egoCollisionCost(q, far, s, nullptr), 0.0);
  std::vector<GuidePair> deep{pairs[4]};
  const double c = s + 1.2;
  EXPECT_NEAR(egoCollisionCost(q, deep, s, nullptr), 3 * s * c * c - 3 * s * s * c + s * s * s,
              1e-9);
}

TEST(EgoCosts, FittingGradientMatchesFiniteDifferencesAndIsAnisotropic) {
  const ControlPoints q = randomPoints(12, 0.32, 1.2, 4);
  std::vector<Vec3> ref;
  for (int i = 0; i < 10; ++i) ref.push_back(Vec3(0.38 * (i + 1), 0.05 * i, 1.0));
  ref[5] = ref[4];  // a zero tangent at one knot
  ref[6] = ref[4];
  const CostFn f = [&](const ControlPoints& p, ControlPoints* g) {
    return egoFittingCost(p, ref, 25.0, 1.0, g);
  };
  EXPECT_LT(gradientError(f, q), 1e-5);
  // Moving along the path is 25x cheaper than moving across it.
  ControlPoints line(3, 12);
  std::vector<Vec3> straight;
  for (int i = 0; i < 12; ++i) line.col(i) = Vec3(0.4 * (i - 1), 0.0, 1.0);
  for (int i = 1; i <= 10; ++i) straight.push_back(line.col(i));
  EXPECT_NEAR(egoFittingCost(line, straight, 25.0, 1.0, nullptr), 0.0, 1e-12);
  ControlPoints along = line, across = line;
  along.row(0).array() += 0.1;
  across.row(1).array() += 0.1;
  const double ca = egoFittingCost(along, straight, 25.0, 1.0, nullptr);
  const double cx = egoFittingCost(across, straight, 25.0, 1.0, nullptr);
  EXPECT_NEAR(cx / ca, 25.0, 1e-6);
}

}  // namespace
}  // namespace vigo
