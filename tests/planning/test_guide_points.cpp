// Circle-based guide points (Alg. 2) and the A* detour under them, on a synthetic map.
#include <gtest/gtest.h>

#include "grid_map.h"
#include "planning/guide_points.h"

namespace vigo {
namespace {

using testing::GridMap;

GridMap pillarMap() {
  GridMap map(Vec3(-2, -5, 0), Vec3(14, 10, 3), 0.1, 0.3);
  map.addCylinder(Vec2(3.0, 0.05), 0.4, 0.0, 3.0);
  return map;
}

ControlPoints straightPoints(const Vec3& a, const Vec3& b, int n) {
  ControlPoints p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = a + (b - a) * (static_cast<double>(i) / (n - 1));
  return p;
}

// Arc-length position of q along a polyline, and its distance to it.
std::pair<double, double> locateOnPolyline(const std::vector<Vec3>& line, const Vec3& q) {
  double best = 1e9, at = 0.0, acc = 0.0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec3 d = line[i + 1] - line[i];
    const double len = d.norm();
    const double s = std::clamp((q - line[i]).dot(d) / (len * len), 0.0, 1.0);
    const double dist = (line[i] + s * d - q).norm();
    if (dist < best) best = dist, at = acc + s * len;
    acc += len;
  }
  return {at, best};
}

TEST(GuidePoints, FindCollisionRunsGivesFreeEnds) {
  std::vector<bool> f(20, false);
  for (int i : {5, 6, 7, 12, 13}) f[static_cast<std::size_t>(i)] = true;
  const auto runs = GuidePointAssigner::findCollisionRuns(f, 3, 16);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].first_free, 4);
  EXPECT_EQ(runs[0].last_free, 8);
  EXPECT_EQ(runs[0].colliding, (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(runs[1].first_free, 11);
  EXPECT_EQ(runs[1].last_free, 14);
}

TEST(GuidePoints, AstarFindsAFreePathAndShortcutKeepsItFree) {
  const GridMap map = pillarMap();
  const Vec3 a(0, 0, 1), b(6, 0, 1);
  const AstarResult r = OccupancyAstar(AstarConfig{}).search(a, b, map);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LT((r.path.front() - a).norm(), 1e-12);
  EXPECT_LT((r.path.back() - b).norm(), 1e-12);
  for (const Vec3& q : r.path) EXPECT_FALSE(map.isInflatedOccupied(q));
  const auto sc = shortcutPath(r.path, map);
  EXPECT_LT(sc.size(), r.path.size());
  for (std::size_t i = 0; i + 1 < sc.size(); ++i)
    EXPECT_FALSE(map.isInflatedOccupiedLine(sc[i], sc[i + 1]));
  // Bounded search: a goal walled in fails with a reason, not a hang.
  GridMap closed(Vec3(-2, -5, 0), Vec3(14, 10, 3), 0.1, 0.0);
  closed.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.2, 20, 3)});
  AstarConfig small;
  small.max_iterations = 500;
  const AstarResult f = OccupancyAstar(small).search(a, b, closed);
  EXPECT_FALSE(f.ok);
  EXPECT_FALSE(f.failure.empty());
}

// The node index of a search is kept per thread between searches (stamped per search): a
// search gives the same path before and after searches of other boxes, planar or in 3D, and a
// start below the height band (outside the search box) is still a node, not a stray index.
TEST(GuidePoints, AstarGivesTheSameAnswerWhateverSearchedBefore) {
  const GridMap map = pillarMap();
  AstarConfig volume;
  volume.planar = false;
  const Vec3 a(0, 0, 1), b(6, 0, 1);
  const AstarResult first = OccupancyAstar(volume).search(a, b, map);
  ASSERT_TRUE(first.ok) << first.failure;
  const AstarResult other = OccupancyAstar(AstarConfig{}).search(Vec3(-1, -3, 1), b, map);
  EXPECT_TRUE(other.ok) << other.failure;
  const AstarResult below = OccupancyAstar(volume).search(Vec3(0, 0, 0.05), b, map);
  EXPECT_FALSE(below.failure.empty() && !below.ok);
  const AstarResult again = OccupancyAstar(volume).search(a, b, map);
  ASSERT_TRUE(again.ok);
  EXPECT_EQ(again.iterations, first.iterations);
  EXPECT_EQ(again.nodes, first.nodes);
  ASSERT_EQ(again.path.size(), first.path.size());
  for (std::size_t i = 0; i < first.path.size(); ++i) EXPECT_EQ(again.path[i], first.path[i]) << i;
}

TEST(GuidePoints, GuidePointsLieOnTheDetourInOrderAndFree) {
  const GridMap map = pillarMap();
  const ControlPoints pts = straightPoints(Vec3(0, 0, 1), Vec3(6, 0, 1), 51);
  std::vector<bool> flagged(static_cast<std::size_t>(pts.cols()), false);
  for (int i = 0; i < pts.cols(); ++i)
    flagged[static_cast<std::size_t>(i)] = map.isInflatedOccupied(pts.col(i));
  const auto runs =
      GuidePointAssigner::findCollisionRuns(flagged, 3, static_cast<int>(pts.cols()) - 4);
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_GE(runs[0].colliding.size(), 5u);

  const GuidePointAssigner assigner{GuidePointConfig{}};
  std::string why;
  const auto a = assigner.assign(pts, runs[0], map, &why);
  ASSERT_TRUE(a.has_value()) << why;
  ASSERT_EQ(a->pairs.size(), runs[0].colliding.size());
  double last_at = -1.0;
  for (std::size_t k = 0; k < a->pairs.size(); ++k) {
    const GuidePair& g = a->pairs[k];
    EXPECT_EQ(g.index, runs[0].colliding[k]);
    const auto [at, dist] = locateOnPolyline(a->detour, g.point);
    EXPECT_LT(dist, 1e-6) << "guide " << k << " is not on the detour";
    EXPECT_GE(at, last_at - 1e-9) << "guide " << k << " out of order";
    last_at = at;
    EXPECT_FALSE(map.isInflatedOccupied(g.point)) << "guide " << k;
    EXPECT_NEAR(g.direction.norm(), 1.0, 1e-12);
    EXPECT_GT((g.point - pts.col(g.index)).dot(g.direction), 0.0);
    EXPECT_EQ(g.direction.z(), 0.0);  // planar by default
  }
  // The detour leaves the chord: the guide points are off the straight line.
  double max_off = 0.0;
  for (const GuidePair& g : a->pairs) max_off = std::max(max_off, std::abs(g.point.y()));
  EXPECT_GT(max_off, 0.6);
}

TEST(GuidePoints, StartInsideTheInflationIsPushedOut) {
  const GridMap map = pillarMap();
  // The first free end sits inside the inflated ring of the pillar.
  const ControlPoints pts = straightPoints(Vec3(2.35, 0.05, 1), Vec3(6, 0.05, 1), 31);
  ASSERT_TRUE(map.isInflatedOccupied(pts.col(0)));
  CollisionRun run;
  run.first_free = 0;
  run.last_free = 20;
  for (int i = 1; i < 20; ++i)
    if (map.isInflatedOccupied(pts.col(i))) run.colliding.push_back(i);
  run.last_free = run.colliding.back() + 1;
  std::string why;
  const auto a = GuidePointAssigner{GuidePointConfig{}}.assign(pts, run, map, &why);
  EXPECT_TRUE(a.has_value()) << why;
}

}  // namespace
}  // namespace vigo
