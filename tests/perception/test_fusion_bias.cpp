// The fusion options that are ours and remove biases of the fused box: the voxels the current
// frame hits (no lag at a walking person's leading edge), the hull through the outermost voxel
// centres (no half-voxel growth of every edge) and the trim of sparse columns and layers
// (depth-noise hits in front of and above a surface). Rendered boxes, no noise: exact.
#include <gtest/gtest.h>

#include "perception/map_depth_fusion.h"
#include "test_support.h"

namespace vigo {
namespace {

const Vec3 kCamera{0.0, 0.0, 1.0};

MapDepthFusionConfig plusFusion() { return test::plusPerceptionStruct().map_depth_fusion; }

// The map after `frames` identical frames of the scene, then one frame of `last` (if any).
OccupancyMap mapOf(const std::vector<Box3>& scene, int frames,
                   const std::vector<Box3>* last = nullptr) {
  OccupancyMap map(test::plusPerceptionStruct().occupancy_map, test::testWorld());
  const Iso3 pose = test::levelCameraPose(kCamera, 0.0);
  for (int i = 0; i < frames; ++i)
    map.integrateDepthFrame(test::renderDepth(scene, pose, i / 30.0));
  if (last != nullptr) map.integrateDepthFrame(test::renderDepth(*last, pose, frames / 30.0));
  return map;
}

RegionProposal proposalAround(const Vec3& c) {
  RegionProposal p;
  p.world_box = test::makeBox(c - Vec3(0.5, 0.5, c.z()), c + Vec3(0.5, 0.5, 2.0 - c.z()));
  return p;
}

std::vector<FusedObstacle> fuse(const MapDepthFusionConfig& c, const OccupancyMap& map,
                                const Vec3& around) {
  return MapDepthFusion(c).refine({proposalAround(around)}, map, nullptr, kCamera);
}

// A person stood at y = 0.5 and has just stepped 0.2 m to y = 0.7: the voxels it entered are
// hit once, not yet occupied. "observed" sees only the old, still occupied part; "hit" sees
// the person where it is now.
TEST(FusionBias, HitVoxelsFollowAPersonThatJustMoved) {
  const std::vector<Box3> before{test::groundSlab(), test::personBox(4.5, 0.5)};
  const std::vector<Box3> after{test::groundSlab(), test::personBox(4.5, 0.7)};
  const OccupancyMap map = mapOf(before, 6, &after);
  MapDepthFusionConfig observed = plusFusion(), hit = plusFusion();
  observed.voxels = MapDepthFusionConfig::Voxels::Observed;
  hit.voxels = MapDepthFusionConfig::Voxels::Hit;
  const auto o = fuse(observed, map, Vec3(4.5, 0.6, 0.9));
  const auto h = fuse(hit, map, Vec3(4.5, 0.6, 0.9));
  ASSERT_EQ(o.size(), 1u);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(h[0].box.center.y(), 0.7, 0.06);
  EXPECT_LT(o[0].box.center.y(), 0.62);  // lags behind by at least the new voxels
}

// A person walking straight at the camera, its face 0.1 m (a voxel) nearer every frame (1.5 m/s
// toward a drone flying 1.5 m/s, at 30 Hz): each voxel its face enters is hit in one frame
// only, and the voxels it left are hidden behind it, still occupied. "observed" (hit and
// occupied) then finds nothing of the person; "hit" finds its face where it is now. This is
// how vigo_plus (observed) loses a person walking up to the drone within about 1.5 m
// (results/vigo_plus.md).
TEST(FusionBias, HitVoxelsKeepAPersonWalkingAtTheCamera) {
  OccupancyMap map(test::plusPerceptionStruct().occupancy_map, test::testWorld());
  const Iso3 pose = test::levelCameraPose(kCamera, 0.0);
  double x = 4.0;
  for (int i = 0; i < 12; ++i, x -= 0.1)
    map.integrateDepthFrame(
        test::renderDepth({test::groundSlab(), test::personBox(x, 0.0)}, pose, i / 30.0));
  x += 0.1;  // where the person stood in the last frame
  MapDepthFusionConfig observed = plusFusion(), hit = plusFusion();
  observed.voxels = MapDepthFusionConfig::Voxels::Observed;
  hit.voxels = MapDepthFusionConfig::Voxels::Hit;
  const auto h = fuse(hit, map, Vec3(x, 0.0, 0.9));
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NEAR(h[0].box.min().x(), x - 0.25, 0.1);  // the face seen now
  EXPECT_TRUE(fuse(observed, map, Vec3(x, 0.0, 0.9)).empty());
}

// A person whose footprint edges are off the voxel grid: y in [-0.15, 0.35], straight ahead
// (only its front face is seen). The outer voxel faces give [-0.2, 0.4], 0.6 m wide; the
// centres [-0.15, 0.35] give the true width.
TEST(FusionBias, HullThroughVoxelCentresHasTheTrueWidth) {
  const std::vector<Box3> scene{test::groundSlab(), test::personBox(4.52, 0.1)};
  const OccupancyMap map = mapOf(scene, 6);
  MapDepthFusionConfig faces = plusFusion(), centres = plusFusion();
  faces.hull_through_centres = false;
  centres.hull_through_centres = true;
  const auto f = fuse(faces, map, Vec3(4.5, 0.1, 0.9));
  const auto c = fuse(centres, map, Vec3(4.5, 0.1, 0.9));
  ASSERT_EQ(f.size(), 1u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(f[0].box.size.y(), 0.6, 1e-6);
  EXPECT_NEAR(c[0].box.size.y(), 0.5, 1e-6);
  EXPECT_NEAR(c[0].box.center.y(), 0.1, 1e-6);
}

// Sparse hits in front of a person (a small blob 0.1 m in front of its face, as stereo noise
// leaves) and above its head (one column a voxel higher) stretch the hull towards the camera
// and the height by a voxel; the trim leaves out columns and layers far below the fullest.
TEST(FusionBias, SparseColumnsAndLayersAreTrimmed) {
  const std::vector<Box3> scene{test::groundSlab(), test::personBox(4.5, 0.5),
                                test::makeBox(Vec3(4.12, 0.45, 1.0), Vec3(4.18, 0.55, 1.15)),
                                test::makeBox(Vec3(4.25, 0.42, 1.8), Vec3(4.3, 0.48, 1.85))};
  const OccupancyMap map = mapOf(scene, 6);
  MapDepthFusionConfig off = plusFusion(), on = plusFusion();
  off.column_min_fraction = 0.0;
  on.column_min_fraction = 0.5;
  off.hull_through_centres = on.hull_through_centres = true;
  off.voxels = on.voxels = MapDepthFusionConfig::Voxels::Observed;
  const auto a = fuse(off, map, Vec3(4.5, 0.5, 0.9));
  const auto b = fuse(on, map, Vec3(4.5, 0.5, 0.9));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  // Untrimmed: the near edge at the blob (x ~4.15), the top a voxel above the head.
  EXPECT_LT(a[0].box.min().x(), 4.2);
  EXPECT_GT(a[0].box.max().z(), 1.85);
  // Trimmed: the near edge at the face (x = 4.25, its voxel centre 4.25), the top at 1.8.
  EXPECT_NEAR(b[0].box.min().x(), 4.25, 0.051);
  EXPECT_NEAR(b[0].box.center.x(), 4.5, 0.051);
  EXPECT_NEAR(b[0].box.max().z(), 1.8, 1e-6);
}

TEST(FusionBias, UnknownOptionsAreRejected) {
  YAML::Node n;
  n["voxels"] = "all";
  EXPECT_THROW(MapDepthFusionConfig::fromConfig(ConfigNode(n, "test.yaml", "")), ConfigError);
  YAML::Node m;
  m["hull"] = "corners";
  EXPECT_THROW(MapDepthFusionConfig::fromConfig(ConfigNode(m, "test.yaml", "")), ConfigError);
  YAML::Node f;
  f["footprint"] = "pixels";
  EXPECT_THROW(MapDepthFusionConfig::fromConfig(ConfigNode(f, "test.yaml", "")), ConfigError);
  YAML::Node t;
  t["point_trim_fraction"] = 0.5;
  EXPECT_THROW(MapDepthFusionConfig::fromConfig(ConfigNode(t, "test.yaml", "")), ConfigError);
  YAML::Node o;
  o["occluder_jump_m"] = -0.3;
  EXPECT_THROW(MapDepthFusionConfig::fromConfig(ConfigNode(o, "test.yaml", "")), ConfigError);
}

}  // namespace
}  // namespace vigo

namespace vigo {
namespace {

// footprint: points. A person off the voxel grid (x in [4.28, 4.78]) walks along y at
// 1 m/s: the hull of the observed voxels is quantised and lags (the hit voxels, vigo_plus's,
// lag less: 0.037 m here); the footprint from the frame's points is where the person is now,
// its near edge on the visible face.
TEST(FusionBias, PointFootprintIsWhereThePersonIsNow) {
  OccupancyMap map(test::plusPerceptionStruct().occupancy_map, test::testWorld());
  const Iso3 pose = test::levelCameraPose(kCamera, 0.0);
  const int frames = 12;
  const double y_now = 0.37 + (frames - 1) / 30.0;
  DepthFrame now;
  for (int i = 0; i < frames; ++i) {
    now = test::renderDepth({test::groundSlab(), test::personBox(4.53, 0.37 + i / 30.0)}, pose,
                            i / 30.0);
    map.integrateDepthFrame(now);
  }
  RegionProposal p = proposalAround(Vec3(4.5, y_now, 0.9));
  p.u_min = 0, p.u_max = now.intrinsics.width - 1, p.v_min = 0, p.v_max = now.intrinsics.height - 1;
  MapDepthFusionConfig voxels = plusFusion(), points = plusFusion();
  voxels.footprint_from_points = false;
  voxels.voxels = MapDepthFusionConfig::Voxels::Observed;
  points.footprint_from_points = true;
  const MapDepthFusion vf(voxels), pf(points);
  std::vector<FusedObstacle> v = vf.refine({p}, map, nullptr, kCamera);
  std::vector<FusedObstacle> q = pf.refine({p}, map, nullptr, kCamera);
  ASSERT_EQ(v.size(), 1u);
  ASSERT_EQ(q.size(), 1u);
  vf.refineFootprints(v, now);  // off: unchanged
  pf.refineFootprints(q, now);
  EXPECT_GT(std::abs(v[0].box.center.y() - y_now), 0.04);
  // Within 2 cm: the side face the camera also sees adds points at the near y edge, which
  // pulls the upper quantile in a little.
  EXPECT_NEAR(q[0].box.center.y(), y_now, 0.02);
  EXPECT_NEAR(q[0].box.min().x(), 4.28, 0.01);
  // The extents lie between the 5 % and 95 % quantiles: a little inside the true 0.5 m.
  EXPECT_NEAR(q[0].box.size.y(), 0.45, 0.02);
  EXPECT_EQ(q[0].box.size.x(), q[0].box.size.y());
  EXPECT_EQ(q[0].box.size.z(), v[0].box.size.z());  // the height stays the voxels'
  // Too few points (the proposal's pixels miss the box): the voxel footprint stays.
  std::vector<FusedObstacle> none = pf.refine({p}, map, nullptr, kCamera);
  none[0].proposal.u_max = 0;
  const Box3 hull = none[0].box;
  pf.refineFootprints(none, now);
  EXPECT_EQ(none[0].box.center, hull.center);
}

}  // namespace
}  // namespace vigo
