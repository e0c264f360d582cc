// EGO's emergency stop in the full lockstep loop with the dynamic vehicle (SE(3) controller),
// the MuJoCo counterpart of the ideal-tracking check in tests/planning/test_ego_planner.cpp:
// a box steps from behind a wall into the drone's lane when the drone is already too close to
// plan around it; EGO stops in front of it and flies on to the goal once it has gone. The
// control is the same scene with the box staying behind the wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "config_copy.h"
#include "perception/perception.h"
#include "planning/ego_planner.h"
#include "runner/episode_runner.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";

// The shipped configs and `ego_still_clears`: EGO with the pixel-skip grid moving between
// frames (cycle_skip_offset). The released map's fixed grid does not clear every voxel the box
// left while the stopped drone hovers with the same rays each frame (the ghosts of
// occupancy_map.h), and whether any are left depends on where the drone stopped; what is tested
// here is the FSM's stop and resume, so the map must clear once the box has gone.
std::string estopConfigs() {
  const std::string dir = test::copyOfShippedConfigs("vigo_estop_cfg");
  std::ofstream(dir + "/ego_still_clears.yaml")
      << "base: ego\nperception:\n  occupancy_map:\n    cycle_skip_offset: true\n";
  return dir;
}

// The lane of tests/data/estop_env.yaml runs along x between wall faces at y = +-0.5.
constexpr double kLaneHalfWidth = 0.5;
// The box steps into the lane when the undisturbed drone is this far from the box's near face:
// inside what EGO flies at max_vel in its emergency time plus the map inflation, so that a stop
// is its only way out.
constexpr double kTriggerGap = 1.6;
// The occupancy map's robot-size inflation (configs/perception.yaml: 0.5 m robot, 0.1 m voxels).
constexpr double kMapInflation = 0.3;

// configs/ego.yaml as shipped. (With the fixed pixel grid of the released map, cycle_skip_offset
// false, some voxels close to a hovering camera are never traced again; when the box's old
// voxels were among them the map kept the lane closed and EGO stayed frozen after its stop: 18
// of 40 timings around the one used here, against none with the cycled grid.)

bool inLane(const Vec3& center, const Vec3& size) {
  return std::abs(center.y()) - 0.5 * size.y() < kLaneHalfWidth;
}

// The box walker as EpisodeRunner instantiates it for a run.
MovingObstacle boxWalker(const SuiteSpec& suite, const std::string& env_name, int run) {
  const EnvironmentSpec& env = suite.environment(env_name);
  const auto movers =
      instantiateMovingObstacles(env, runSeed(suite.seed, env_name, run), env.goals[0],
                                 suite.episode.start_clearance_m, suite.episode.time_limit_s);
  return movers.at(0);
}

// First time (10 ms steps) the box is in the lane; nullopt if never before t_max.
std::optional<double> laneEntryTime(const MovingObstacle& box, double t_max) {
  for (int k = 0; k * 0.01 <= t_max; ++k)
    if (inLane(box.trajectory.position(k * 0.01), box.size)) return k * 0.01;
  return std::nullopt;
}

// The smallest x of the box's near face over the part of its path inside the lane.
double nearestFaceInLane(const MovingObstacle& box) {
  double x = std::numeric_limits<double>::infinity();
  for (int k = 0; k * 0.01 <= box.trajectory.period(); ++k) {
    const Vec3 c = box.trajectory.position(k * 0.01);
    if (inLane(c, box.size)) x = std::min(x, c.x() - 0.5 * box.size.x());
  }
  return x;
}

// Distance along x from the drone to the box's near face (negative once level with it).
double gapAhead(const Vec3& drone, const MovingObstacle& box, double t) {
  return box.trajectory.position(t).x() - 0.5 * box.size.x() - drone.x();
}

// Depth pixels (every second row and column) whose back-projected point lies on the part of the
// box inside the lane.
int pixelsOnBoxInLane(const DepthFrame& f, const DynamicObstacle& box) {
  const CameraIntrinsics& c = f.intrinsics;
  const Vec3 half = 0.5 * box.size + Vec3::Constant(0.05);
  int n = 0;
  for (int v = 0; v < c.height; v += 2) {
    for (int u = 0; u < c.width; u += 2) {
      const double z = f.at(u, v);
      if (z <= 0.0) continue;
      const Vec3 p = f.world_T_camera * Vec3((u - c.cx) / c.fx * z, (v - c.cy) / c.fy * z, z);
      if (std::abs(p.y()) < kLaneHalfWidth &&
          ((p - box.position).cwiseAbs() - half).maxCoeff() <= 0.0)
        ++n;
    }
  }
  return n;
}

// True if the inflated map blocks the lane's centre line at flight height within 3 m ahead:
// what EGO's safety check runs into (the walls' inflation stays off the centre line).
bool centreLineBlockedAhead(const StaticMapView& map, const Vec3& drone, double x_max) {
  for (double x = drone.x() + 0.3; x <= std::min(drone.x() + 3.0, x_max); x += map.resolution())
    if (map.isInflatedOccupied(Vec3(x, 0.0, 1.0))) return true;
  return false;
}

// One episode as the test saw it, frame by frame (depth frames, 30 Hz).
struct EstopFlight {
  EpisodeResult result;
  EpisodeTrace trace;
  MovingObstacle box;
  int emergency_stops{0};
  double emergency_range_m{0.0};  // max_vel x emergency_time_s of the planner that flew
  double first_seen_s{-1.0};      // first frame showing the box inside the lane
  double first_in_map_s{-1.0};    // first frame after which the map blocks the centre line
  double first_stop_s{-1.0};      // first frame after EGO called an emergency stop
  double resumed_s{-1.0};         // first frame executing a trajectory after the last stop
  Vec3 drone_at_seen{Vec3::Zero()};
  Vec3 drone_at_stop{Vec3::Zero()};
};

EstopFlight fly(const SuiteSpec& suite, const std::string& env_name, int run) {
  EstopFlight out;
  out.box = boxWalker(suite, env_name, run);
  EpisodeOptions opt;
  opt.trace = &out.trace;
  opt.on_view = [&](const DepthFrame& f, World& world, const Perception& perception,
                    const Planner& planner) {
    const auto* ego = dynamic_cast<const EgoPlanner*>(&planner);
    ASSERT_NE(ego, nullptr);
    const double t = f.time_s;
    const Vec3 drone = world.vehicleState().position;
    const std::vector<DynamicObstacle> truth = world.movingObstaclesAt(t);
    ASSERT_EQ(truth.size(), 1u);
    out.emergency_range_m = ego->config().max_vel * ego->config().emergency_time_s;
    if (out.first_seen_s < 0.0 && pixelsOnBoxInLane(f, truth[0]) >= 20) {
      out.first_seen_s = t;
      out.drone_at_seen = drone;
    }
    if (out.first_in_map_s < 0.0 &&
        centreLineBlockedAhead(perception.staticMap(), drone,
                               world.environment().bounds_max.x() - 0.5))
      out.first_in_map_s = t;
    if (ego->emergencyStops() > out.emergency_stops) {
      if (out.first_stop_s < 0.0) {
        out.first_stop_s = t;
        out.drone_at_stop = drone;
      }
      out.resumed_s = -1.0;
    }
    out.emergency_stops = ego->emergencyStops();
    if (out.emergency_stops > 0 && out.resumed_s < 0.0 && ego->state() == EgoFsmState::kExecTraj)
      out.resumed_s = t;
  };
  static const std::string configs = estopConfigs();
  EpisodeRunner runner(suite, configs);
  out.result = runner.run(env_name, "ego_still_clears", run, 1, opt);
  return out;
}

}  // namespace

TEST(EgoEmergencyStop, StopsForABoxSteppingIntoTheLaneAndResumesWhenItHasGone) {
  const SuiteSpec suite = loadSuite(kData + "estop_suite.yaml");
  const double t_max = suite.episode.time_limit_s;

  // Control: the box walks behind the wall only; EGO flies the lane without stopping.
  const EstopFlight clear = fly(suite, "estop_clear", 0);
  ASSERT_FALSE(laneEntryTime(clear.box, t_max)) << "the control box must stay out of the lane";
  EXPECT_EQ(clear.result.outcome, Outcome::Success) << clear.result.reason;
  EXPECT_EQ(clear.emergency_stops, 0);

  // When the undisturbed drone of the control is kTriggerGap from the box's path.
  const double face_x = nearestFaceInLane(boxWalker(suite, "estop", 0));
  ASSERT_TRUE(std::isfinite(face_x)) << "the box must cross the lane in estop_env.yaml";
  double trigger_s = -1.0;
  for (const TraceSample& s : clear.trace.samples)
    if (s.position.x() >= face_x - kTriggerGap) {
      trigger_s = s.t;
      break;
    }
  ASSERT_GT(trigger_s, 0.0);

  // The box's phase is drawn per run: take the first run whose box steps into the lane then
  // (within 0.1 s), so that the scene does not depend on what the generator happens to draw.
  int run = -1;
  for (int r = 0; r < 1000 && run < 0; ++r) {
    const auto entry = laneEntryTime(boxWalker(suite, "estop", r), t_max);
    if (entry && std::abs(*entry - trigger_s) <= 0.1) run = r;
  }
  ASSERT_GE(run, 0) << "no run lets the box step in at t = " << trigger_s << " s";
  const EstopFlight f = fly(suite, "estop", run);
  const MovingObstacle& box = f.box;
  const double entry_s = *laneEntryTime(box, t_max);

  // The box's first exit from the lane; the slowest speed while it was in the lane.
  double leave_s = -1.0, min_speed = std::numeric_limits<double>::infinity(), min_speed_s = -1.0;
  for (const TraceSample& s : f.trace.samples) {
    if (s.t < entry_s || leave_s >= 0.0) continue;
    if (!inLane(box.trajectory.position(s.t), box.size)) {
      leave_s = s.t;
      continue;
    }
    EXPECT_GT(gapAhead(s.position, box, s.t), 0.3)
        << "level with the box in the lane at t = " << s.t;
    if (s.velocity.norm() < min_speed) {
      min_speed = s.velocity.norm();
      min_speed_s = s.t;
    }
  }
  std::cout << "[ estop ] run " << run << ": box in the lane " << entry_s << " to " << leave_s
            << " s, seen at " << f.first_seen_s << " s (gap "
            << gapAhead(f.drone_at_seen, box, f.first_seen_s)
            << " m), centre line blocked in the map at " << f.first_in_map_s << " s, stop at "
            << f.first_stop_s << " s (gap " << gapAhead(f.drone_at_stop, box, f.first_stop_s)
            << " m), slowest " << min_speed << " m/s at " << min_speed_s << " s, resumed at "
            << f.resumed_s << " s, " << f.emergency_stops << " stop(s), min clearance "
            << f.result.min_clearance_dynamic_m << " m, " << outcomeName(f.result.outcome) << " at "
            << f.result.flight_time_s << " s\n";

  // EGO called an emergency stop, after the box came into view, which was sudden: the drone was
  // already within what it flies in its emergency time (plus the map inflation) of the box.
  EXPECT_GE(f.emergency_stops, 1);
  ASSERT_GE(f.first_seen_s, 0.0);
  ASSERT_GE(f.first_stop_s, 0.0);
  EXPECT_GE(f.first_stop_s, f.first_seen_s);
  EXPECT_LT(gapAhead(f.drone_at_seen, box, f.first_seen_s), f.emergency_range_m + kMapInflation);

  // While the box was in the lane ahead the drone came to rest (EGO leaves EMERGENCY_STOP below
  // 0.1 m/s) and never got level with it (checked above).
  ASSERT_GT(leave_s, 0.0) << "the box must leave the lane before the episode ends";
  EXPECT_LT(min_speed, 0.1);

  // It resumed after the stop and reached the goal without touching anything.
  EXPECT_GT(f.resumed_s, f.first_stop_s);
  EXPECT_EQ(f.result.outcome, Outcome::Success) << f.result.reason;
  EXPECT_GT(f.result.flight_time_s, leave_s);
  EXPECT_GT(f.result.min_clearance_dynamic_m, 0.3);
}

}  // namespace vigo
