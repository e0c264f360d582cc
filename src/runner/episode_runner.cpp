#include "runner/episode_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/box.h"
#include "runner/episode_facts.h"
#include "sensors/depth_camera.h"
#include "sim/world.h"

namespace vigo {

namespace {
using Clock = std::chrono::steady_clock;  // timings only, never in a decision
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0);
  return v[std::min(i, v.size() - 1)];
}
}  // namespace

void TrajectoryDigest::add(double v) {
  unsigned char bytes[sizeof(double)];
  std::memcpy(bytes, &v, sizeof(double));
  for (unsigned char b : bytes) {
    h_ ^= b;
    h_ *= 0x100000001b3ULL;
  }
}

std::string TrajectoryDigest::hex() const {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h_;
  return s.str();
}

EpisodeRunner::EpisodeRunner(const SuiteSpec& suite, std::string configs_dir)
    : suite_(suite), configs_dir_(std::move(configs_dir)) {}

MethodSpec EpisodeRunner::method(const std::string& name) const {
  MethodSpec m;
  {
    const std::lock_guard<std::mutex> lock(loaded_mutex_);
    auto it = loaded_.find(name);
    if (it == loaded_.end()) it = loaded_.emplace(name, loadMethod(name, configs_dir_)).first;
    m = it->second;
  }
  // A deep copy: YAML nodes share their data, and no caller may change the kept one.
  m.resolved = YAML::Clone(m.resolved);
  if (override_.IsDefined() && override_.IsMap()) m.resolved = mergeYaml(m.resolved, override_);
  return m;
}

EpisodeResult EpisodeRunner::run(const std::string& env_name, const std::string& method_name,
                                 int run, int goal, const EpisodeOptions& options) const {
  const auto wall0 = Clock::now();
  const EnvironmentSpec& env = suite_.environment(env_name);
  if (goal < 1 || goal > env.numTrajectories())
    throw ConfigError(env.file, 0, "goals",
                      "goal " + std::to_string(goal) + " out of range (1.." +
                          std::to_string(env.numTrajectories()) + ")");
  if (run < 0) throw ConfigError(suite_.file, 0, "runs", "run must be >= 0");
  const MethodSpec method = this->method(method_name);
  const EpisodeSpec& ep = suite_.episode;

  EpisodeResult result;
  result.key =
      EpisodeKey{method_name, env_name, run, goal, episodeSeed(suite_.seed, env_name, run, goal)};
  const Vec3 start = env.goals[goal - 1];
  const Vec3 target = env.goals[goal];
  const double start_yaw = std::atan2(target.y() - start.y(), target.x() - start.x());

  // Moving obstacles depend on the run only: every goal and method of a run sees the same people.
  std::vector<MovingObstacle> movers = instantiateMovingObstacles(
      env, runSeed(suite_.seed, env_name, run), start, ep.start_clearance_m, ep.time_limit_s);
  // The suite's camera, and the method's rig of more cameras of the same kind if it has one.
  CameraSpec camera_spec = suite_.camera;
  camera_spec.extra_yaw_deg = rigExtraYawsDeg(method);
  World world(env, std::move(movers), camera_spec, ep, start, start_yaw);
  DepthCamera camera(world, camera_spec, deriveSeed(result.key.seed, "depth_noise"));
  std::vector<std::unique_ptr<DepthCamera>> rig;
  for (int i = 1; i < world.numCameras(); ++i)
    rig.push_back(std::make_unique<DepthCamera>(
        world, camera_spec, deriveSeed(result.key.seed, "depth_noise_" + std::to_string(i)), i));
  std::vector<DepthFrame> rig_frames(rig.size());
  std::unique_ptr<Perception> perception = makeMethodPerception(method, env.bounds());
  std::unique_ptr<Planner> planner = makePlanner(method);

  // What the planner may know of its own cameras: their yaws on the body and half angle.
  std::vector<double> view_yaws_rad{0.0};
  for (const double deg : camera_spec.extra_yaw_deg) view_yaws_rad.push_back(deg * M_PI / 180.0);
  const double view_half_angle_rad = std::atan(0.5 * camera_spec.width / camera_spec.fx);

  VehicleState state = world.vehicleState();
  planner->reset(state, target);
  if (options.trace) {
    options.trace->samples.clear();
    options.trace->start = start;
    options.trace->goal = target;
  }

  const double dt = world.timestep();
  const long steps_total = static_cast<long>(std::ceil(ep.time_limit_s / dt));
  const double frame_period = 1.0 / suite_.camera.rate_hz;
  const double odom_period = 1.0 / ep.odometry_hz;
  long next_frame = 0, next_odom = 0;  // event counters; event n is due at n * period
  DepthFrame frame;
  std::vector<DynamicObstacle> obstacles, side_cut_movers;
  TrajectoryDigest digest;
  double path_length = 0.0;
  Vec3 last_pos = state.position;
  double min_static = std::numeric_limits<double>::infinity();
  double min_dynamic = std::numeric_limits<double>::infinity();
  bool holding = false;
  double hold_since = 0.0;
  Setpoint hold_sp;
  std::vector<double> plan_ms;
  std::vector<std::string> mover_names;
  for (const auto& m : world.movers()) mover_names.push_back(m.name);
  FactsRecorder facts(mover_names);

  bool finished = false;
  bool frame_fresh = false;  // a frame was rendered since the last planner tick
  for (long k = 0; k <= steps_total && !finished; ++k) {
    const double t = k * dt;
    state = world.vehicleState();
    state.time_s = t;

    // Depth frame -> perception (30 Hz).
    if (t + 1e-9 >= next_frame * frame_period) {
      ++next_frame;
      frame_fresh = true;
      auto t0 = Clock::now();
      world.updateKinematics();
      camera.render(&frame);
      for (std::size_t i = 0; i < rig.size(); ++i) rig[i]->render(&rig_frames[i]);
      result.timings.render_ms += msSince(t0);
      result.timings.frames += 1;
      if (options.on_frame) options.on_frame(result.timings.frames - 1, frame);
      PerceptionInput in;
      in.frame = &frame;
      for (const DepthFrame& f : rig_frames) in.rig_frames.push_back(&f);
      in.state = state;
      in.true_moving_obstacles = world.movingObstaclesAt(t);
      t0 = Clock::now();
      perception->processFrame(in);
      obstacles = perception->dynamicObstacles();
      side_cut_movers = perception->sideCutMovers();
      result.timings.perception_ms += msSince(t0);
      t0 = Clock::now();
      facts.addFrame(frame, in.rig_frames, in.true_moving_obstacles, obstacles);
      result.timings.facts_ms += msSince(t0);
      if (options.on_perception) options.on_perception(in, *perception);
    }

    // Odometry -> planner tick (100 Hz), bookkeeping of the flown trajectory.
    if (t + 1e-9 >= next_odom * odom_period) {
      ++next_odom;
      PlannerInput pin;
      pin.time_s = t;
      pin.state = state;
      pin.map = &perception->staticMap();
      pin.obstacles = obstacles;
      pin.side_cut_movers = side_cut_movers;
      pin.view_yaws_rad = view_yaws_rad;
      pin.view_half_angle_rad = view_half_angle_rad;
      pin.goal = target;
      const auto t0 = Clock::now();
      planner->tick(pin);
      const double ms = msSince(t0);
      result.timings.planning_ms += ms;
      if (options.on_planner_tick) options.on_planner_tick(pin, *planner, *perception);
      if (options.on_view && frame_fresh) options.on_view(frame, world, *perception, *planner);
      frame_fresh = false;

      digest.add(t);
      digest.add(state.position);
      digest.add(state.velocity);
      path_length += (state.position - last_pos).norm();
      last_pos = state.position;
      min_static = std::min(min_static, staticClearance(env, state.position));
      for (const auto& o : world.movingObstaclesAt(t)) {
        min_dynamic =
            std::min(min_dynamic, signedDistance(Box3{o.position, o.size}, state.position));
      }
    }

    // Setpoint, or hold position when the planner has no valid trajectory.
    std::optional<Setpoint> sp = planner->setpoint(t);
    if (!sp) {
      if (!holding) {
        holding = true;
        hold_since = t;
        hold_sp = Setpoint{};
        hold_sp.position = state.position;
        hold_sp.yaw = state.yaw();
        facts.holdBegan(t, state.position, world.movingObstaclesAt(t));
      }
      sp = hold_sp;
      if (t - hold_since > ep.freeze_timeout_s) {
        result.outcome = Outcome::Freeze;
        const std::string why = planner->lastFailure();
        std::ostringstream s;
        s << "no valid trajectory for " << ep.freeze_timeout_s << " s"
          << (why.empty() ? "" : ": " + why);
        result.reason = s.str();
        result.flight_time_s = t;
        facts.ended(EndEvent::NoPathTimeout);
        finished = true;
        break;
      }
    } else {
      if (holding) facts.holdEnded();
      holding = false;
    }
    if (options.trace && (k % std::max(1L, std::lround(odom_period / dt))) == 0)
      options.trace->samples.push_back(
          TraceSample{t, state.position, state.velocity, state.yaw(), sp->position, holding});

    const auto tp = Clock::now();
    world.step(*sp);
    result.timings.physics_ms += msSince(tp);

    const double t1 = (k + 1) * dt;
    if (auto contact = world.droneContact()) {
      result.outcome = Outcome::Collision;
      result.reason = "contact with " + *contact;
      result.flight_time_s = t1;
      // Geom names are unique in a MuJoCo model; a moving obstacle's geom bears its name.
      int mover = -1;
      for (std::size_t i = 0; i < mover_names.size() && mover < 0; ++i)
        if (mover_names[i] == *contact) mover = static_cast<int>(i);
      facts.ended(mover >= 0 ? EndEvent::MovingContact : EndEvent::StaticContact, mover);
      finished = true;
    } else if ((world.vehicleState().position - target).norm() <= ep.goal_tolerance_m) {
      result.outcome = Outcome::Success;
      result.reason = "goal reached";
      result.flight_time_s = t1;
      facts.ended(EndEvent::GoalReached);
      finished = true;
    }
  }
  if (!finished) {
    result.outcome = Outcome::Freeze;
    result.reason = "time limit reached";
    result.flight_time_s = ep.time_limit_s;
    facts.ended(EndEvent::TimeLimit);
  }
  const VehicleState end = world.vehicleState();
  path_length += (end.position - last_pos).norm();
  digest.add(end.position);
  digest.add(static_cast<double>(static_cast<int>(result.outcome)));

  const PlannerStats& ps = planner->stats();
  result.path_length_m = path_length;
  result.min_clearance_static_m = std::isfinite(min_static) ? min_static : 1e9;
  result.min_clearance_dynamic_m = std::isfinite(min_dynamic) ? min_dynamic : 1e9;
  result.replans = ps.replans;
  result.planner_failures = ps.failures;
  result.digest = digest.hex();
  result.facts = facts.facts();
  result.timings.plan_median_ms = percentile(ps.plan_wall_ms, 0.5);
  result.timings.plan_p99_ms = percentile(ps.plan_wall_ms, 0.99);
  result.timings.wall_ms = msSince(wall0);
  (void)plan_ms;
  return result;
}

}  // namespace vigo
