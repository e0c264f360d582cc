// Uniform cubic B-spline: evaluation against finite differences, derivative control points,
// least-squares fitting and uniform time scaling.
#include <gtest/gtest.h>

#include "core/rng.h"
#include "planning/bspline.h"

namespace vigo {
namespace {

ControlPoints randomPoints(int n, std::uint64_t seed) {
  Rng rng(seed);
  ControlPoints p(3, n);
  for (int i = 0; i < n; ++i)
    p.col(i) = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1));
  return p;
}

TEST(Bspline, DerivativesMatchFiniteDifferences) {
  const BsplineTrajectory traj(randomPoints(12, 7), 0.25);
  ASSERT_TRUE(traj.valid());
  EXPECT_NEAR(traj.duration(), 9 * 0.25, 1e-12);
  Rng rng(11);
  const double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    const double t = rng.uniform(h, traj.duration() - h);
    const Vec3 v_fd = (traj.position(t + h) - traj.position(t - h)) / (2 * h);
    const Vec3 a_fd = (traj.velocity(t + h) - traj.velocity(t - h)) / (2 * h);
    EXPECT_LT((traj.velocity(t) - v_fd).norm(), 1e-6 * (1 + v_fd.norm())) << "t=" << t;
    EXPECT_LT((traj.acceleration(t) - a_fd).norm(), 1e-5 * (1 + a_fd.norm())) << "t=" << t;
  }
}

TEST(Bspline, DerivativeControlPointsDescribeTheDerivativeSplines) {
  const double dt = 0.2;
  const BsplineTrajectory traj(randomPoints(10, 3), dt);
  const ControlPoints v = traj.velocityControlPoints();
  const ControlPoints a = traj.accelerationControlPoints();
  const ControlPoints j = traj.jerkControlPoints();
  ASSERT_EQ(v.cols(), 9);
  ASSERT_EQ(a.cols(), 8);
  ASSERT_EQ(j.cols(), 7);
  for (int s = 0; s < traj.numSegments(); ++s) {
    const double t = s * dt;
    // At a knot the quadratic velocity spline is the mean of two control points and the
    // linear acceleration spline equals one control point.
    EXPECT_LT((traj.velocity(t) - 0.5 * (v.col(s) + v.col(s + 1))).norm(), 1e-9);
    EXPECT_LT((traj.acceleration(t) - a.col(s)).norm(), 1e-9);
    // Jerk is constant over a segment.
    const Vec3 jerk =
        (traj.acceleration(t + 0.75 * dt) - traj.acceleration(t + 0.25 * dt)) / (0.5 * dt);
    EXPECT_LT((jerk - j.col(s)).norm(), 1e-8 * (1 + jerk.norm()));
  }
}

TEST(Bspline, BoundaryControlPointsGiveTheExactState) {
  const Vec3 p(1, 2, 3), v(0.5, -1, 0.2), a(0.3, 0.1, -2);
  const double dt = 0.1;
  const auto q = BsplineTrajectory::boundaryControlPoints(p, v, a, dt);
  ControlPoints pts(3, 6);
  for (int i = 0; i < 3; ++i) pts.col(i) = q[static_cast<std::size_t>(i)];
  for (int i = 3; i < 6; ++i) pts.col(i) = Vec3(5, 5, 5);
  const BsplineTrajectory traj(pts, dt);
  EXPECT_LT((traj.position(0) - p).norm(), 1e-12);
  EXPECT_LT((traj.velocity(0) - v).norm(), 1e-12);
  EXPECT_LT((traj.acceleration(0) - a).norm(), 1e-12);
}

TEST(Bspline, FitReproducesAStraightLineAndItsVelocity) {
  const double dt = 0.1;
  const Vec3 p0(1, -1, 1), v(1.2, 0.4, 0.0);
  std::vector<Vec3> samples;
  for (int i = 0; i < 30; ++i) samples.push_back(p0 + v * (i * dt));
  BsplineBoundary bd;
  bd.start_velocity = bd.end_velocity = v;
  const auto q = BsplineTrajectory::fit(samples, dt, bd);
  ASSERT_TRUE(q.has_value());
  ASSERT_EQ(q->cols(), 32);
  const BsplineTrajectory traj(*q, dt);
  for (int i = 0; i < 30; ++i) EXPECT_LT((traj.position(i * dt) - samples[i]).norm(), 1e-9);
  EXPECT_LT((traj.velocity(0) - v).norm(), 1e-9);
  EXPECT_LT((traj.velocity(traj.duration()) - v).norm(), 1e-9);
  EXPECT_LT(traj.acceleration(0.5).norm(), 1e-7);
}

TEST(Bspline, FitFollowsTheBoundaryVelocities) {
  // A path that starts moving sideways and ends at rest: the boundary rows pull the fitted
  // derivatives toward the requested states.
  const double dt = 0.1;
  std::vector<Vec3> samples;
  for (int i = 0; i < 25; ++i) samples.push_back(Vec3(0.1 * i, 0.0, 1.0));
  BsplineBoundary bd;
  bd.start_velocity = Vec3(1.0, 0.0, 0.0);
  bd.end_velocity = Vec3(1.0, 0.0, 0.0);
  const auto q = BsplineTrajectory::fit(samples, dt, bd);
  ASSERT_TRUE(q.has_value());
  const BsplineTrajectory traj(*q, dt);
  EXPECT_NEAR(traj.velocity(0).x(), 1.0, 1e-6);
  EXPECT_NEAR(traj.velocity(traj.duration()).x(), 1.0, 1e-6);
  EXPECT_FALSE(BsplineTrajectory::fit({Vec3::Zero()}, dt, bd).has_value());
  EXPECT_FALSE(BsplineTrajectory::fit(samples, 0.0, bd).has_value());
}

TEST(Bspline, TimeScalingSlowsDownUniformly) {
  const BsplineTrajectory traj(randomPoints(12, 5), 0.1);
  const double f = traj.feasibilityScale(1.5, 2.0, 0.01);
  ASSERT_GE(f, 1.0);
  const BsplineTrajectory slow = traj.timeScaled(f);
  EXPECT_NEAR(slow.duration(), f * traj.duration(), 1e-12);
  EXPECT_LE(slow.maxSpeed(0.01), 1.5 * (1 + 1e-9));
  EXPECT_LE(slow.maxAccelerationNorm(0.01), 2.0 * (1 + 1e-9));
  const double t = 0.37 * traj.duration();
  EXPECT_LT((slow.position(f * t) - traj.position(t)).norm(), 1e-12);
  EXPECT_LT((slow.velocity(f * t) - traj.velocity(t) / f).norm(), 1e-9);
}

}  // namespace
}  // namespace vigo
