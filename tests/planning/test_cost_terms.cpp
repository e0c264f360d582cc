// Every cost term's analytic gradient against central finite differences, and the
// receding-horizon distance field against its geometric definition.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/rng.h"
#include "planning/cost_terms.h"

namespace vigo {
namespace {

using CostFn = std::function<double(const ControlPoints&, ControlPoints*)>;

// Relative error of the analytic gradient against central differences.
double gradientError(const CostFn& f, const ControlPoints& p) {
  ControlPoints g = ControlPoints::Zero(3, p.cols());
  f(p, &g);
  ControlPoints fd = ControlPoints::Zero(3, p.cols());
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    for (int d = 0; d < 3; ++d) {
      ControlPoints a = p, b = p;
      a(d, i) += h;
      b(d, i) -= h;
      fd(d, i) = (f(a, nullptr) - f(b, nullptr)) / (2 * h);
    }
  return (g - fd).norm() / std::max(fd.norm(), 1e-8);
}

ControlPoints wigglyPath(int n, double dt, std::uint64_t seed, double noise) {
  Rng rng(seed);
  ControlPoints p(3, n);
  for (int i = 0; i < n; ++i)
    p.col(i) = Vec3(2.0 * i * dt + rng.uniform(-noise, noise), rng.uniform(-noise, noise),
                    1.0 + rng.uniform(-noise, noise));
  return p;
}

TEST(CostTerms, ControlLimitGradient) {
  const double dt = 0.1;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    // 2 m/s nominal with noise: some velocity and acceleration components beyond the limits.
    const ControlPoints p = wigglyPath(20, dt, seed, 0.05);
    const CostFn f = [&](const ControlPoints& q, ControlPoints* g) {
      return controlLimitCost(q, dt, 1.5, 2.0, g);
    };
    ASSERT_GT(f(p, nullptr), 0.0);
    EXPECT_LT(gradientError(f, p), 1e-5) << "seed " << seed;
  }
  // Within the limits the cost is zero.
  ControlPoints slow(3, 8);
  for (int i = 0; i < 8; ++i) slow.col(i) = Vec3(0.1 * i, 0, 1);
  EXPECT_EQ(controlLimitCost(slow, 0.1, 1.5, 2.0, nullptr), 0.0);
}

TEST(CostTerms, SmoothnessGradient) {
  const double dt = 0.1;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const ControlPoints p = wigglyPath(15, dt, seed, 0.1);
    const CostFn f = [&](const ControlPoints& q, ControlPoints* g) {
      return smoothnessCost(q, dt, g);
    };
    EXPECT_LT(gradientError(f, p), 1e-5) << "seed " << seed;
  }
}

TEST(CostTerms, StaticGuideGradientInAllBranches) {
  const double d_safe = 0.5;
  Rng rng(42);
  for (int k = 0; k < 200; ++k) {
    ControlPoints p = wigglyPath(10, 0.1, 100 + k, 0.3);
    std::vector<GuidePair> pairs;
    for (int i = 3; i < 7; ++i) {
      const Vec3 dir =
          Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
      // Signed distance spread over all branches: far inside (quadratic part), cubic part,
      // satisfied.
      const double sd = rng.uniform(-1.5, 1.0);
      pairs.push_back(GuidePair{i, Vec3(p.col(i) - sd * dir), dir});
    }
    for (const GuidePenaltyShape shape :
         {GuidePenaltyShape::kCubic, GuidePenaltyShape::kCubicQuadratic}) {
      const CostFn f = [&](const ControlPoints& q, ControlPoints* g) {
        return staticGuideCost(q, pairs, d_safe, g, shape);
      };
      if (f(p, nullptr) == 0.0) continue;
      EXPECT_LT(gradientError(f, p), 1e-5) << "case " << k;
    }
  }
  // The penalty is C1 at e = d_safe and zero for satisfied constraints.
  double g1, g2;
  EXPECT_NEAR(guidePenalty(d_safe - 1e-9, d_safe, &g1), guidePenalty(d_safe + 1e-9, d_safe, &g2),
              1e-8);
  EXPECT_NEAR(g1, g2, 1e-7);
  EXPECT_EQ(guidePenalty(-0.1, d_safe, &g1), 0.0);
  // The paper's Eqn. 6 is the cubic everywhere; the continuation is gentler beyond d_safe.
  EXPECT_DOUBLE_EQ(guidePenalty(1.5, d_safe, &g1, GuidePenaltyShape::kCubic), 1.5 * 1.5 * 1.5);
  EXPECT_DOUBLE_EQ(g1, 3.0 * 1.5 * 1.5);
  EXPECT_LT(guidePenalty(1.5, d_safe, &g2, GuidePenaltyShape::kCubicQuadratic), 1.5 * 1.5 * 1.5);
}

// Distance from p to the boundary of the convex hull of circle(c, r) and apex, by sampling.
double hullBoundaryDistance(const Vec2& c, double r, const Vec2& apex, const Vec2& p) {
  const Vec2 axis = (apex - c).normalized();
  const Vec2 nrm(-axis.y(), axis.x());
  const double len = (apex - c).norm();
  const double phi = std::acos(r / len);
  const Vec2 a = c + r * (std::cos(phi) * axis - std::sin(phi) * nrm);
  const Vec2 b = c + r * (std::cos(phi) * axis + std::sin(phi) * nrm);
  double best = 1e9;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    // Arc from B around the back to A.
    const double ang = phi + (2 * M_PI - 2 * phi) * i / n;
    const Vec2 q = c + r * (std::cos(ang) * axis + std::sin(ang) * nrm);
    best = std::min(best, (q - p).norm());
    const double s = static_cast<double>(i) / n;
    best = std::min(best, (a + s * (apex - a) - p).norm());
    best = std::min(best, (b + s * (apex - b) - p).norm());
  }
  return best;
}

DynamicObstacle walker(const Vec3& pos, const Vec3& vel) {
  DynamicObstacle o;
  o.id = 1;
  o.position = pos;
  o.velocity = vel;
  o.size = Vec3(0.5, 0.5, 1.8);
  return o;
}

TEST(RecedingHorizonField, PenetrationIsTheDepthIntoTheCone) {
  RecedingHorizonParams params;
  params.prediction_horizon_s = 2.0;
  params.safety_distance_m = 0.5;
  params.radius = ObstacleRadius::kHalfDiagonal;
  params.vertical_band = true;
  const DynamicObstacle o = walker(Vec3(1, 2, 0.9), Vec3(1.0, 0.5, 0));
  const RecedingHorizonField field({o}, params);
  ASSERT_EQ(field.size(), 1u);
  const double r = 0.5 * std::sqrt(0.5) + 0.5;
  const Vec2 c(1, 2), apex = c + 2.0 * Vec2(1.0, 0.5);
  Rng rng(9);
  int inside = 0, case2 = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 p(rng.uniform(-0.5, 4.0), rng.uniform(0.5, 4.5), 1.0);
    const double dd = field.penetration(0, p, nullptr);
    if (dd <= 0.0) continue;
    ++inside;
    if ((p.head<2>() - c).norm() > r) ++case2;
    EXPECT_NEAR(dd, hullBoundaryDistance(c, r, apex, p.head<2>()), 2e-3) << p.transpose();
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(case2, 5);
  // The apex is the tip: past it nothing, just before it a thin positive depth.
  const Vec2 dir = (apex - c).normalized();
  EXPECT_LT(
      field.penetration(0, Vec3(apex.x() + 0.1 * dir.x(), apex.y() + 0.1 * dir.y(), 1.0), nullptr),
      0.0);
  EXPECT_GT(
      field.penetration(0, Vec3(apex.x() - 0.1 * dir.x(), apex.y() - 0.1 * dir.y(), 1.0), nullptr),
      0.0);
  // Far above the obstacle: unaffected with the vertical band (ours), affected without it
  // (the paper's planar field).
  EXPECT_LT(field.penetration(0, Vec3(1, 2, 3.5), nullptr), 0.0);
  RecedingHorizonParams planar = params;
  planar.vertical_band = false;
  EXPECT_NEAR(RecedingHorizonField({o}, planar).penetration(0, Vec3(1, 2, 3.5), nullptr), r, 1e-12);
  // The ICRA-era radius: the obstacle's smaller half width plus the safety distance.
  RecedingHorizonParams released = planar;
  released.radius = ObstacleRadius::kMinHalfWidth;
  EXPECT_NEAR(RecedingHorizonField({o}, released).penetration(0, Vec3(1, 2, 1.0), nullptr),
              0.25 + 0.5, 1e-12);
}

TEST(RecedingHorizonField, CircleOnlyIgnoresThePrediction) {
  RecedingHorizonParams params;
  params.use_prediction = false;
  const DynamicObstacle o = walker(Vec3(0, 0, 0.9), Vec3(1.0, 0, 0));
  const RecedingHorizonField circle({o}, params);
  params.use_prediction = true;
  const RecedingHorizonField cone({o}, params);
  const Vec3 ahead(1.6, 0, 1.0);
  EXPECT_LT(circle.penetration(0, ahead, nullptr), 0.0);
  EXPECT_GT(cone.penetration(0, ahead, nullptr), 0.0);
  const Vec3 behind(-0.5, 0.1, 1.0);
  EXPECT_NEAR(circle.penetration(0, behind, nullptr), cone.penetration(0, behind, nullptr), 1e-12);
}

// The analytic gradient of obstacle 0's penetration at p against central differences; the
// field is planar, so its z component is zero.
void expectGradientMatchesFiniteDifferences(const RecedingHorizonField& field, const Vec3& p) {
  Vec3 g = Vec3::Zero();
  field.penetration(0, p, &g);
  const double h = 1e-7;
  Vec3 fd;
  for (int d = 0; d < 3; ++d) {
    Vec3 a = p, c = p;
    a[d] += h;
    c[d] -= h;
    fd[d] = (field.penetration(0, a, nullptr) - field.penetration(0, c, nullptr)) / (2 * h);
  }
  EXPECT_LT((g - fd).norm() / std::max(fd.norm(), 1e-8), 1e-5) << p.transpose();
  EXPECT_EQ(g.z(), 0.0);
}

// The same at 200 random points (x in [x_lo, x_hi], |y| <= 1.5, off the axis y = 0, where the
// field has a ridge) inside obstacle 0's region; returns how many were inside.
int expectGradientsInside(const RecedingHorizonField& field, Rng& rng, double x_lo, double x_hi) {
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 p(rng.uniform(x_lo, x_hi), rng.uniform(-1.5, 1.5), 1.0);
    if (std::abs(p.y()) < 1e-3 || field.penetration(0, p, nullptr) <= 0.0) continue;
    ++checked;
    expectGradientMatchesFiniteDifferences(field, p);
  }
  return checked;
}

// tube (ours, the released field's shape): the full safe radius along the whole prediction.
// Just before the apex the cone is a thin tip; the tube is as deep there as beside the person.
// Its depth is r minus the distance to the segment O_0 O_k, and its gradient matches finite
// differences.
TEST(RecedingHorizonField, TheTubeKeepsTheFullRadiusAlongThePrediction) {
  RecedingHorizonParams params;
  params.prediction_horizon_s = 2.0;
  params.safety_distance_m = 0.8;
  params.radius = ObstacleRadius::kHalfDiagonal;
  const DynamicObstacle o = walker(Vec3(0, 0, 0.9), Vec3(1.0, 0.0, 0));  // apex at (2, 0)
  const RecedingHorizonField cone({o}, params);
  params.shape = FieldShape::kTube;
  const RecedingHorizonField tube({o}, params);
  const double r = 0.5 * std::sqrt(0.5) + 0.8;
  // 1.8 m ahead, 0.6 m aside: outside the cone's tip (0.14 m wide there), inside the tube.
  const Vec3 ahead(1.8, 0.6, 1.0);
  EXPECT_LT(cone.penetration(0, ahead, nullptr), 0.0);
  EXPECT_NEAR(tube.penetration(0, ahead, nullptr), r - 0.6, 1e-12);
  // Beyond the apex: measured from it. Behind the person: the circle, as the cone.
  EXPECT_NEAR(tube.penetration(0, Vec3(2.5, 0.0, 1.0), nullptr), r - 0.5, 1e-12);
  // A walker slower than r / T has no cone beyond its circle; the tube still reaches ahead.
  const DynamicObstacle slow = walker(Vec3(0, 0, 0.9), Vec3(0.5, 0.0, 0));  // apex at (1, 0)
  params.shape = FieldShape::kCone;
  EXPECT_LT(RecedingHorizonField({slow}, params).penetration(0, Vec3(1.0, 1.0, 1.0), nullptr), 0.0);
  params.shape = FieldShape::kTube;
  EXPECT_NEAR(RecedingHorizonField({slow}, params).penetration(0, Vec3(1.0, 1.0, 1.0), nullptr),
              r - 1.0, 1e-12);
  const Vec3 behind(-0.5, 0.3, 1.0);
  EXPECT_NEAR(tube.penetration(0, behind, nullptr), cone.penetration(0, behind, nullptr), 1e-12);
  Rng rng(13);
  EXPECT_GT(expectGradientsInside(tube, rng, -1.5, 2.5), 30);
}

// FieldShape::kFrustum (ours): the hull of the safe circle and, at the predicted
// position, the collision circle (obstacle radius + the check's margin). Its depth lies between
// the cone's and the tube's; a slow walker, whose cone is its circle alone, still reaches ahead;
// the gradient matches finite differences.
TEST(RecedingHorizonField, TheFrustumShrinksToTheCollisionCircle) {
  RecedingHorizonParams params;
  params.prediction_horizon_s = 2.0;
  params.safety_distance_m = 0.8;
  params.radius = ObstacleRadius::kHalfDiagonal;
  const DynamicObstacle o = walker(Vec3(0, 0, 0.9), Vec3(1.0, 0.0, 0));  // O_k at (2, 0)
  const RecedingHorizonField cone({o}, params);
  RecedingHorizonParams tube_params = params;
  tube_params.shape = FieldShape::kTube;
  const RecedingHorizonField tube({o}, tube_params);
  params.shape = FieldShape::kFrustum;
  params.end_margin_m = 0.45;
  const RecedingHorizonField frustum({o}, params);
  const double half = 0.5 * std::sqrt(0.5), r = half + 0.8, end = half + 0.45;
  EXPECT_NEAR(frustum.penetration(0, Vec3(2.0, 0.0, 1.0), nullptr), end, 1e-12);
  EXPECT_NEAR(frustum.penetration(0, Vec3(2.5, 0.0, 1.0), nullptr), end - 0.5, 1e-12);
  EXPECT_NEAR(frustum.penetration(0, Vec3(-0.5, 0.3, 1.0), nullptr), r - std::hypot(0.5, 0.3),
              1e-12);
  const Vec3 ahead(1.8, 0.6, 1.0);
  const double dc = cone.penetration(0, ahead, nullptr),
               df = frustum.penetration(0, ahead, nullptr);
  EXPECT_LT(dc, 0.0);
  EXPECT_GT(df, 0.0);
  EXPECT_LT(df, tube.penetration(0, ahead, nullptr));
  // A walker at 0.5 m/s: the cone is its circle; the frustum reaches 1 m + the end radius ahead.
  const DynamicObstacle slow = walker(Vec3(0, 0, 0.9), Vec3(0.5, 0.0, 0));
  RecedingHorizonParams cone_params = params;
  cone_params.shape = FieldShape::kCone;
  EXPECT_LT(RecedingHorizonField({slow}, cone_params).penetration(0, Vec3(1.5, 0, 1), nullptr),
            0.0);
  EXPECT_NEAR(RecedingHorizonField({slow}, params).penetration(0, Vec3(1.5, 0, 1), nullptr),
              end - 0.5, 1e-12);
  Rng rng(17);
  int checked = 0;
  for (const DynamicObstacle& w : {o, slow})
    checked += expectGradientsInside(RecedingHorizonField({w}, params), rng, -1.5, 3.0);
  EXPECT_GT(checked, 60);
}

TEST(RecedingHorizonField, GradientInBothCasesAndNearBoundaries) {
  RecedingHorizonParams params;
  params.prediction_horizon_s = 2.0;
  params.safety_distance_m = 0.6;
  const DynamicObstacle o = walker(Vec3(0, 0, 0.9), Vec3(0.8, 0.3, 0));
  const RecedingHorizonField field({o}, params);
  const double r = 0.5 * std::sqrt(0.5) + 0.6;
  const Vec2 axis = Vec2(0.8, 0.3).normalized(), nrm(-axis.y(), axis.x());
  const double len = 2.0 * Vec2(0.8, 0.3).norm();
  const double phi = std::acos(r / len);
  std::vector<Vec2> pts;
  Rng rng(5);
  for (int k = 0; k < 100; ++k) pts.push_back(Vec2(rng.uniform(-1.5, 2.5), rng.uniform(-1.5, 1.5)));
  // Near the edge between case 1 and case 2 (the radius to a tangent point), on both sides.
  for (double side : {-1.0, 1.0})
    for (double eps : {-1e-3, 1e-3})
      for (double rho : {0.3, 0.6, 0.9}) {
        const double ang = side * (phi + eps);
        pts.push_back(rho * r * (std::cos(ang) * axis + std::sin(ang) * nrm));
      }
  // Just inside the outer boundary, in the circle and along a tangent line.
  pts.push_back((r - 1e-3) * (-axis));
  const Vec2 b = r * (std::cos(phi) * axis + std::sin(phi) * nrm), apex = len * axis;
  const Vec2 inward = -(std::cos(phi) * axis + std::sin(phi) * nrm);
  pts.push_back(0.5 * (b + apex) + 1e-3 * inward);
  int checked = 0;
  for (const Vec2& q : pts) {
    const Vec3 p(q.x(), q.y(), 1.0);
    // Stay off the symmetry axis, where the field has a ridge (not differentiable).
    if (std::abs(q.dot(nrm)) < 1e-4) continue;
    if (field.penetration(0, p, nullptr) <= 0.0) continue;
    ++checked;
    expectGradientMatchesFiniteDifferences(field, p);
  }
  EXPECT_GT(checked, 30);

  // The summed cost over control points, with two obstacles.
  const RecedingHorizonField two({o, walker(Vec3(1.5, 0.5, 0.9), Vec3(-0.5, 0.0, 0))}, params);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng r2(seed);
    ControlPoints p(3, 12);
    for (int i = 0; i < 12; ++i) p.col(i) = Vec3(-0.5 + 0.25 * i, r2.uniform(-0.8, 0.8), 1.0);
    const CostFn f = [&](const ControlPoints& q, ControlPoints* g) { return two.cost(q, 3, 8, g); };
    if (f(p, nullptr) == 0.0) continue;
    EXPECT_LT(gradientError(f, p), 1e-5) << "seed " << seed;
  }
}

}  // namespace
}  // namespace vigo
