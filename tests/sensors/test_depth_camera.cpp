// Depth accuracy of the simulated D435i (noise off): known geometry reads known depth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sensors/depth_camera.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";

DepthFrame renderAt(const SuiteSpec& s, const std::string& env_name, const Vec3& pos, double yaw) {
  const EnvironmentSpec& env = s.environment(env_name);
  World world(env, {}, s.camera, s.episode, pos, yaw);
  world.setVehiclePose(pos, yaw);
  world.updateKinematics();
  DepthCamera cam(world, s.camera, 1);
  DepthFrame f;
  cam.render(&f);
  return f;
}
}  // namespace

TEST(DepthCamera, FlatWallReadsItsDistanceEverywhere) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const DepthFrame f = renderAt(s, "wall", Vec3(0, 0, 4), 0.0);
  ASSERT_EQ(f.intrinsics.width, 640);
  ASSERT_EQ(f.intrinsics.height, 480);
  // Camera at body x + 0.09; wall face at x = 5.0: z-depth 4.91 m at every pixel.
  const double expected = 5.0 - 0.09;
  const int w = 640, h = 480;
  const int probes[5][2] = {{w / 2, h / 2}, {0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}};
  for (const auto& p : probes) EXPECT_NEAR(f.at(p[0], p[1]), expected, 1e-3) << p[0] << "," << p[1];
  double worst = 0;
  for (float z : f.depth_m) worst = std::max(worst, std::abs(z - expected));
  EXPECT_LT(worst, 1e-3);
}

TEST(DepthCamera, CameraPoseFollowsTheBody) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const DepthFrame f = renderAt(s, "wall", Vec3(1, 0.5, 4), 0.0);
  EXPECT_NEAR(f.world_T_camera.translation().x(), 1.09, 1e-9);
  EXPECT_NEAR(f.world_T_camera.translation().z(), 4.095, 1e-9);
  // Optical z looks along world +x, optical x along world -y, optical y along world -z.
  const Mat3 r = f.world_T_camera.linear();
  EXPECT_NEAR((r.col(2) - Vec3(1, 0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((r.col(0) - Vec3(0, -1, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((r.col(1) - Vec3(0, 0, -1)).norm(), 0, 1e-9);
  EXPECT_NEAR(f.at(320, 240), 5.0 - 1.09, 1e-3);
}

TEST(DepthCamera, ARigCameraLooksAlongItsYaw) {
  // A rig of the forward camera and one turned 90 deg to the left. The drone faces -y, so the
  // turned camera faces the wall at x = 5 from body (0, 0.09, 0.095), which is world
  // (0.09, 0, 4.095): z-depth 4.91 m everywhere, as the forward camera reads it facing +x.
  SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  s.camera.extra_yaw_deg = {90.0};
  const Vec3 pos(0, 0, 4);
  World world(s.environment("wall"), {}, s.camera, s.episode, pos, -M_PI / 2);
  world.setVehiclePose(pos, -M_PI / 2);
  world.updateKinematics();
  ASSERT_EQ(world.numCameras(), 2);
  DepthCamera side(world, s.camera, 1, 1);
  DepthFrame f;
  side.render(&f);
  EXPECT_NEAR((f.world_T_camera.translation() - Vec3(0.09, 0, 4.095)).norm(), 0, 1e-9);
  const Mat3 r = f.world_T_camera.linear();
  EXPECT_NEAR((r.col(2) - Vec3(1, 0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((r.col(0) - Vec3(0, -1, 0)).norm(), 0, 1e-9);
  double worst = 0;
  for (float z : f.depth_m) worst = std::max(worst, std::abs(z - 4.91));
  EXPECT_LT(worst, 1e-3);
  // The forward camera of the same rig faces -y, away from the wall.
  DepthCamera front(world, s.camera, 1, 0);
  front.render(&f);
  EXPECT_NEAR((f.world_T_camera.linear().col(2) - Vec3(0, -1, 0)).norm(), 0, 1e-9);
  EXPECT_THROW(DepthCamera(world, s.camera, 1, 2), std::invalid_argument);
}

TEST(DepthCamera, BoxAppearsWhereThePinholeModelPutsIt) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const DepthFrame f = renderAt(s, "box", Vec3(0, 0, 4), 0.0);
  const CameraIntrinsics& k = f.intrinsics;
  // Box front face at x = 3.99 (centre 4.09, depth 0.2), y in [0.8, 1.2], z in [4.395, 4.795].
  const Vec3 cam(0.09, 0.0, 4.095);
  const double zf = 3.99 - cam.x();
  auto u_of = [&](double y) { return k.cx + k.fx * (-(y - cam.y())) / zf; };
  auto v_of = [&](double z) { return k.cy + k.fy * (-(z - cam.z())) / zf; };
  const double u_centre = u_of(1.0), v_centre = v_of(4.595);
  EXPECT_NEAR(
      f.at(static_cast<int>(std::lround(u_centre)), static_cast<int>(std::lround(v_centre))), zf,
      1e-3);
  // Measured extent of the box in the image vs the prediction (within one pixel).
  int umin = 10000, umax = -1, vmin = 10000, vmax = -1;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      if (std::abs(f.at(u, v) - zf) < 0.01) {
        umin = std::min(umin, u), umax = std::max(umax, u);
        vmin = std::min(vmin, v), vmax = std::max(vmax, v);
      }
  EXPECT_NEAR(umin, u_of(1.2), 1.0);
  EXPECT_NEAR(umax, u_of(0.8), 1.0);
  EXPECT_NEAR(vmin, v_of(4.795), 1.0);
  EXPECT_NEAR(vmax, v_of(4.395), 1.0);
  // Far wall behind it.
  EXPECT_NEAR(f.at(600, 240), 10.0 - 0.09, 1e-3);
}

TEST(DepthCamera, NoiseIsSeededAndFollowsTheStereoModel) {
  SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  s.camera.noise = true;
  const EnvironmentSpec& env = s.environment("wall");
  World world(env, {}, s.camera, s.episode, Vec3(0, 0, 4), 0.0);
  world.updateKinematics();
  DepthCamera a(world, s.camera, 5), b(world, s.camera, 5), c(world, s.camera, 6);
  DepthFrame fa, fb, fc;
  a.render(&fa);
  b.render(&fb);
  c.render(&fc);
  EXPECT_EQ(fa.depth_m, fb.depth_m);
  EXPECT_NE(fa.depth_m, fc.depth_m);
  double sum = 0, sum2 = 0;
  for (float z : fa.depth_m) {
    const double e = z - 4.91;
    sum += e, sum2 += e * e;
  }
  const double n = static_cast<double>(fa.depth_m.size());
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  const double expected = 4.91 * 4.91 * 0.08 / (386.2 * 0.05);
  EXPECT_NEAR(sigma, expected, 0.05 * expected);
}

TEST(DepthCamera, DroneGeomsAreInvisibleToItsCamera) {
  // Nothing in front of the camera but the drone's own hull: every pixel must be the wall.
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const DepthFrame f = renderAt(s, "wall", Vec3(0, 0, 4), 0.0);
  for (float z : f.depth_m) ASSERT_GT(z, 4.0f);
}

TEST(DepthCamera, LeavingOutGeomsOutsideTheViewKeepsTheImageBitForBit) {
  // The forest and the corridor of the paper suite, with their people, from every trajectory's
  // start looking along it and turned by 60 and 150 degrees: the frame drawn without the geoms
  // that lie wholly outside the view equals the frame drawn with every geom, bit for bit, and
  // geoms were left out (else this would test nothing).
  SuiteSpec s = loadSuite(std::string(VIGO_SOURCE_DIR) + "/scenarios/paper.yaml");
  s.camera.noise = false;
  long culled = 0;
  for (const char* name : {"forest", "corridor"}) {
    const EnvironmentSpec& env = s.environment(name);
    auto movers =
        instantiateMovingObstacles(env, runSeed(s.seed, env.name, 0), env.goals[0], 1.5, 40);
    World world(env, std::move(movers), s.camera, s.episode, env.goals[0], 0.0);
    DepthCamera cam(world, s.camera, 1);
    for (int g = 0; g < env.numTrajectories(); ++g) {
      for (const double turn : {0.0, 1.047, 2.618}) {
        const Vec3 a = env.goals[g], b = env.goals[g + 1];
        world.setVehiclePose(a, std::atan2(b.y() - a.y(), b.x() - a.x()) + turn);
        world.placeMovers(1.7 * g);
        world.updateKinematics();
        DepthFrame with, without;
        DepthCamera::setCullingAllowed(false);
        cam.render(&without);
        EXPECT_EQ(cam.lastCulledGeoms(), 0);
        DepthCamera::setCullingAllowed(true);
        cam.render(&with);
        culled += cam.lastCulledGeoms();
        ASSERT_EQ(with.depth_m.size(), without.depth_m.size());
        long differ = 0;
        for (std::size_t i = 0; i < with.depth_m.size(); ++i)
          differ += std::memcmp(&with.depth_m[i], &without.depth_m[i], sizeof(float)) != 0;
        EXPECT_EQ(differ, 0) << name << " trajectory " << g << " turned " << turn;
      }
    }
  }
  EXPECT_GT(culled, 0);
}

}  // namespace vigo
