// tools/gazebo_world_to_yaml.py on a small hand-written world: the saved <state> pose wins over
// the <model> pose, link and collision poses compose, a floor slab is left out, and the
// obstacle plugin's loop, speeds and waypoints become a patrol with whole-second legs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/scenario.h"

namespace vigo {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& command, int* exit_code) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

const char* kWorld = R"(<sdf version='1.7'>
  <world name='default'>
    <model name="person1_0.5_0.5_1.8">
      <pose>0 0 0 0 0 0</pose>
      <link name="link"><collision name="bottom"><pose>0 0 0.01 0 0 1.57</pose>
        <geometry><box><size>0.35 0.75 0.02</size></box></geometry></collision></link>
      <plugin name="obstacle_motion" filename="libobstaclePathPlugin.so">
        <loop>1</loop><velocity>0.5</velocity><angular_velocity>0.8</angular_velocity>
        <path><waypoint>1.0 1.0 0.0</waypoint><waypoint>3.0 1.0 0.0</waypoint><waypoint>3.0 2.0 0.0</waypoint></path>
      </plugin>
    </model>
    <model name="person2_0.4_0.6_1.7">
      <plugin name="obstacle_motion" filename="libobstaclePathPlugin.so">
        <loop>0</loop><orientation>0</orientation>
        <path><waypoint>-1 -1 0</waypoint><waypoint>-1 -3 0</waypoint></path>
      </plugin>
    </model>
    <model name='ground_plane'><static>1</static><link name='link'><collision name='c'>
      <geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry></collision></link></model>
    <model name='room'>
      <pose>5 5 0 0 -0 0</pose>
      <link name='Wall_0'>
        <collision name='Wall_0_Collision'><geometry><box><size>10.15 0.15 2.5</size></box></geometry>
          <pose>0 0 1.25 0 -0 0</pose></collision>
        <pose>0 4 0 0 -0 1.5708</pose>
      </link>
      <link name='Wall_9'>
        <collision name='Wall_9_Collision'><geometry><box><size>10 10 0.05</size></box></geometry>
          <pose>0 0 0.025 0 -0 0</pose></collision>
        <pose>0 0 0 0 -0 0</pose>
      </link>
      <static>1</static>
    </model>
    <model name='box_1_1_2'>
      <pose>7 7 0 0 -0 0</pose>
      <link name='Wall_0'><collision name='c'><geometry><box><size>1 1 2</size></box></geometry>
        <pose>0 0 1 0 -0 0</pose></collision><pose>-0.5 -1 0 0 -0 0</pose></link>
      <static>1</static>
    </model>
    <state world_name='default'>
      <model name='room'><pose>0 0 0 0 -0 0</pose>
        <link name='Wall_0'><pose>0 4 0 0 0 1.5708</pose></link></model>
    </state>
  </world>
</sdf>
)";

TEST(GazeboTranslation, SmallWorld) {
  const fs::path dir = fs::path(VIGO_BINARY_DIR) / "test_tmp" / "gazebo_translation";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.world") << kWorld;
  int code = -1;
  const std::string fragment =
      run("/usr/bin/python3 '" + std::string(VIGO_SOURCE_DIR) +
              "/tools/gazebo_world_to_yaml.py' '" + (dir / "tiny.world").string() + "'",
          &code);
  ASSERT_EQ(code, 0) << fragment;
  EXPECT_NE(fragment.find("Left out: room_Wall_9"), std::string::npos) << fragment;
  EXPECT_NE(fragment.find("box_1_1_2: no <state> entry"), std::string::npos) << fragment;
  const EnvironmentSpec env =
      parseEnvironment(parseConfigText("name: tiny\nbounds: {min: [-5, -5, 0], max: [10, 10, "
                                       "3]}\nstart: [0, -4]\ngoals: [[2, -4]]\n" +
                                           fragment,
                                       "tiny.yaml"));
  ASSERT_EQ(env.shapes.size(), 2u);  // the wall and the box; no slab, no ground plane
  EXPECT_EQ(env.shapes[0].name, "room_Wall_0");
  EXPECT_NEAR((env.shapes[0].center - Vec3(0, 4, 1.25)).norm(), 0.0, 1e-9);  // at the state pose
  EXPECT_EQ(env.shapes[0].size, Vec3(10.15, 0.15, 2.5));
  EXPECT_NEAR(env.shapes[0].yaw, 1.5708, 1e-12);
  EXPECT_EQ(env.shapes[1].name, "box_1_1_2");
  EXPECT_NEAR((env.shapes[1].center - Vec3(6.5, 6, 1)).norm(), 0.0,
              1e-9);  // model pose * link pose
  ASSERT_EQ(env.moving.size(), 2u);
  const MovingObstacleSpec& p1 = env.moving[0];
  EXPECT_EQ(p1.name, "person1");
  EXPECT_TRUE(p1.loop);
  EXPECT_EQ(p1.waypoints.size(), 3u);
  EXPECT_EQ(p1.speed_min, 0.5);
  EXPECT_EQ(p1.turn_rate_rad_s, 0.8);
  EXPECT_EQ(p1.leg_timing, LegTiming::WholeSeconds);
  EXPECT_EQ(p1.size, Vec3(0.5, 0.5, 1.8));
  const MovingObstacleSpec& p2 = env.moving[1];  // the plugin's defaults; orientation 0: no turns
  EXPECT_FALSE(p2.loop);
  EXPECT_EQ(p2.speed_min, 1.0);
  EXPECT_EQ(p2.turn_rate_rad_s, 0.0);
  EXPECT_EQ(p2.size, Vec3(0.4, 0.6, 1.7));
  // The loop closes: 2 + 1 + 2.24 m at 0.5 m/s, timed 4 + 2 + 4 s, and its three turns in
  // place add up to one full turn.
  const auto movers = instantiateMovingObstacles(env, 1, env.goals[0], 1.5, 40);
  EXPECT_NEAR(movers[0].trajectory.period(), 10.0 + 2 * M_PI / 0.8, 1e-9);
  // A missing file is an error.
  run("/usr/bin/python3 '" + std::string(VIGO_SOURCE_DIR) + "/tools/gazebo_world_to_yaml.py' '" +
          (dir / "none.world").string() + "' 2>&1",
      &code);
  EXPECT_NE(code, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vigo
