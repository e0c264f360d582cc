// Scenarios as data: a suite names environments and the episode settings; an environment
// describes static geometry, a seeded forest, moving obstacles, the start and the goals.
// Parsing validates everything and reports errors with file, line and key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/types.h"
#include "sim/obstacle_motion.h"

namespace vigo {

// What one input may ask for, so that no file makes the tools allocate without bound or run
// for hours (each is well above what the shipped suites use; see README, "Limits").
namespace limits {
inline constexpr int kMaxRuns = 1000;             // a suite's `runs` (shipped: 20)
inline constexpr int kMaxGoals = 100;             // an environment's `goals` (shipped: 7)
inline constexpr int kMaxStaticShapes = 1000;     // `static` entries (shipped: at most 22)
inline constexpr int kMaxMovingObstacles = 100;   // `moving` entries (shipped: at most 9)
inline constexpr int kMaxWaypoints = 100;         // a patrol's `waypoints` (shipped: at most 6)
inline constexpr int kMaxForestTrees = 500;       // forest density x region area (shipped: 36)
inline constexpr double kMaxWorldExtentM = 1000;  // every axis of `bounds` (shipped: at most 43 m)
}  // namespace limits

// A static shape. Boxes may be rotated about z (walls are boxes); cylinders are vertical.
struct StaticShape {
  enum class Kind { Box, Cylinder };
  Kind kind{Kind::Box};
  std::string name;
  Vec3 center{Vec3::Zero()};
  Vec3 size{Vec3::Zero()};  // box: full extents in its own frame; cylinder: (2r, 2r, height)
  double yaw{0.0};          // box rotation about z
  double radius() const { return 0.5 * size.x(); }
  // Signed distance from a point to the shape's surface (negative inside).
  double distance(const Vec3& p) const;
};

struct ForestSpec {
  bool enabled{false};
  Vec2 region_min{Vec2::Zero()}, region_max{Vec2::Zero()};
  double density_per_m2{0.1};
  double radius_min{0.15}, radius_max{0.3};
  double height_min{2.0}, height_max{3.0};
  double min_spacing_m{1.0};  // between pillar surfaces
  double keep_clear_m{1.0};   // around the start and the goals (surface distance)
  std::uint64_t seed{1};
};

// A moving obstacle's pattern; its speed and phase are drawn per run.
struct MovingObstacleSpec {
  enum class Pattern { Patrol, Crossing, Wander };
  Pattern pattern{Pattern::Patrol};
  std::string name;
  std::vector<Vec2> waypoints;  // patrol: the waypoints; crossing: from, to
  Vec2 region_min{Vec2::Zero()}, region_max{Vec2::Zero()};  // wander
  double speed_min{0.5}, speed_max{1.5};
  // Turns in place at every waypoint at this rate (rad/s; 0 = instantly, the default). The
  // authors' Gazebo obstaclePathPlugin turned every obstacle in place at 0.8 rad/s (almost 4 s
  // standing at each reversal, at 0.5 m/s); our people reverse at once by default, a harder
  // test of tracking and avoidance (with 0.8 rad/s, EGO's success on the CI episodes rose from
  // 15 to 19 of 21). `vigo track-eval --obstacle-speed 0.5 --turn-rate 0.8` measures Table I in
  // their conditions.
  double turn_rate_rad_s{0.0};
  // Patrol only: p0 .. pn p0 as a closed loop (the authors' <loop>1) instead of back and forth.
  bool loop{false};
  // Exact legs (length / speed) or whole-second legs as the authors' plugin timed them.
  LegTiming leg_timing{LegTiming::Exact};
  Vec3 size{0.5, 0.5, 1.8};
};

// A suite's `moving:` block: how every moving obstacle of every environment of the suite walks,
// whatever the environment files say. Unset fields leave the environments' own values.
struct MovingOverride {
  std::optional<double> speed_min, speed_max;  // both or neither
  std::optional<double> turn_rate_rad_s;
  std::optional<LegTiming> leg_timing;
  bool empty() const { return !speed_min && !turn_rate_rad_s && !leg_timing; }
};

struct EnvironmentSpec {
  std::string name;
  std::string file;
  Vec3 bounds_min{Vec3::Zero()}, bounds_max{Vec3::Zero()};
  double flight_height{1.0};
  std::vector<Vec3> goals;  // goals[0] is the start; trajectory i flies goals[i-1] -> goals[i]
  std::vector<StaticShape> shapes;  // after forest generation
  ForestSpec forest;
  std::vector<MovingObstacleSpec> moving;
  Box3 bounds() const { return Box3{0.5 * (bounds_min + bounds_max), bounds_max - bounds_min}; }
  int numTrajectories() const { return static_cast<int>(goals.size()) - 1; }
};

struct CameraSpec {
  int width{640}, height{480};
  double fx{386.2};
  double rate_hz{30.0};
  double min_range_m{0.2}, max_range_m{10.0};
  bool noise{true};
  double baseline_m{0.05}, subpixel_px{0.08}, dropout_prob{0.0};
  Vec3 offset{0.09, 0.0, 0.095};  // camera position in the body frame
  // A rig of more cameras of the same kind (a method's `sensor_rig`, never a suite's): the
  // yaw of each on the body, degrees, counter-clockwise from the forward camera. Each sits at
  // `offset` turned by its yaw about the body's z axis. Empty: the single camera.
  std::vector<double> extra_yaw_deg;
};

struct EpisodeSpec {
  double time_limit_s{60.0};
  double freeze_timeout_s{5.0};
  double goal_tolerance_m{0.5};
  bool ideal_vehicle{false};
  double physics_hz{500.0};
  double odometry_hz{100.0};
  double start_clearance_m{1.5};  // moving obstacles never start closer than this to the drone
};

struct SuiteSpec {
  std::string name;
  std::string file;
  std::uint64_t seed{1};
  int runs{1};
  std::vector<std::string> methods;
  std::vector<EnvironmentSpec> environments;
  CameraSpec camera;
  EpisodeSpec episode;
  MovingOverride moving;  // already applied to `environments`
  const EnvironmentSpec& environment(const std::string& name) const;  // throws
};

// Parse and validate (throws ConfigError naming file, line and key).
SuiteSpec loadSuite(const std::string& path);
EnvironmentSpec loadEnvironment(const std::string& path);
EnvironmentSpec parseEnvironment(const ConfigNode& root);

// Variations of an environment for parameter sweeps (applied after loading).
void setForestDensity(EnvironmentSpec& env, double density_per_m2);      // regenerates the forest
void setObstacleSpeed(EnvironmentSpec& env, double speed_mps);           // every moving obstacle
void setObstacleTurnRate(EnvironmentSpec& env, double turn_rate_rad_s);  // every moving obstacle
void setObstacleCount(EnvironmentSpec& env, int count);                  // keep the first `count`
// A suite's `moving:` block, to every moving obstacle of the environment.
void applyMovingOverride(EnvironmentSpec& env, const MovingOverride& moving);

// Names of the leg timings as written in the YAML files ("exact", "whole_seconds").
const char* legTimingName(LegTiming timing);

// The moving obstacles of one run: patterns instantiated with speeds and phases drawn from
// the run seed.
struct MovingObstacle {
  std::string name;
  Vec3 size{0.5, 0.5, 1.8};
  ObstacleTrajectory trajectory;
};
std::vector<MovingObstacle> instantiateMovingObstacles(const EnvironmentSpec& env,
                                                       std::uint64_t run_seed,
                                                       const Vec3& drone_start,
                                                       double start_clearance_m, double horizon_s);

// Seeds: run r of a suite; episode (run, goal) seed.
std::uint64_t runSeed(std::uint64_t suite_seed, const std::string& env, int run);
std::uint64_t episodeSeed(std::uint64_t suite_seed, const std::string& env, int run, int goal);

// Distance from a point to the nearest static shape surface (large if none).
double staticClearance(const EnvironmentSpec& env, const Vec3& p);

}  // namespace vigo
