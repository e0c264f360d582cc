#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/box.h"
#include "core/rng.h"

namespace vigo {

namespace fs = std::filesystem;

double StaticShape::distance(const Vec3& p) const {
  if (kind == Kind::Cylinder) {
    const double dr = Vec2(p.x() - center.x(), p.y() - center.y()).norm() - radius();
    const double dz = std::abs(p.z() - center.z()) - 0.5 * size.z();
    if (dr <= 0 && dz <= 0) return std::max(dr, dz);
    return Vec2(std::max(dr, 0.0), std::max(dz, 0.0)).norm();
  }
  return signedDistance(Box3{center, size}, yaw, p);
}

namespace {

// The elements of a list of at most `max` entries (the error names the key and the limit).
std::vector<ConfigNode> boundedElements(const ConfigNode& list, int max, const std::string& what) {
  list.expectSequence();
  if (list.yaml().size() > static_cast<std::size_t>(max))
    list.fail("expected at most " + std::to_string(max) + " " + what + ", got " +
              std::to_string(list.yaml().size()));
  return list.elements();
}

// Pillars a forest asks for: density x region area, rounded as generateForest rounds it.
// Refused above the limit (also a non-finite area), before anything is generated.
std::string forestTreesError(double density_per_m2, const Vec2& ext) {
  const double trees = density_per_m2 * ext.x() * ext.y();
  if (trees < limits::kMaxForestTrees + 0.5) return "";
  std::ostringstream s;
  s << "forest of " << trees << " pillars (density " << density_per_m2 << " per m^2 x region "
    << ext.x() << " x " << ext.y() << " m); expected at most " << limits::kMaxForestTrees
    << " (lower forest.density or shrink forest.region)";
  return s.str();
}

Vec2 asVec2(const ConfigNode& n) {
  if (!n.isSequence() || n.yaml().size() != 2) n.fail("expected a list of 2 numbers [x, y]");
  const auto v = n.asDoubles();
  return Vec2(v[0], v[1]);
}

// A [lo, hi] range or a single number.
void readRange(const ConfigNode& parent, const std::string& key, double* lo, double* hi,
               double min_allowed, bool strictly_positive) {
  if (!parent.has(key)) return;
  const ConfigNode n = parent.at(key);
  if (n.isScalar()) {
    *lo = *hi = n.asDouble();
  } else {
    const auto v = n.asDoubles();
    if (v.size() != 2) n.fail("expected a number or a range [min, max]");
    *lo = v[0];
    *hi = v[1];
  }
  if (*lo > *hi) n.fail("expected min <= max");
  if (strictly_positive ? !(*lo > min_allowed) : (*lo < min_allowed)) {
    std::ostringstream s;
    s << "expected values " << (strictly_positive ? "> " : ">= ") << min_allowed;
    n.fail(s.str());
  }
}

StaticShape parseShape(const ConfigNode& n, int index, double default_height) {
  n.expectMap();
  const std::string type = n.getString("type");
  StaticShape s;
  s.name = n.getString("name", type + "_" + std::to_string(index));
  if (type == "wall") {
    n.expectKeys({"type", "name", "from", "to", "thickness", "height", "base"});
    const Vec2 a = asVec2(n.at("from")), b = asVec2(n.at("to"));
    const double t = n.getPositive("thickness", 0.2);
    const double h = n.getPositive("height", default_height);
    const double base = n.getDouble("base", 0.0);
    const double len = (b - a).norm();
    if (len <= 0) n.at("to").fail("wall has zero length (from == to)");
    s.kind = StaticShape::Kind::Box;
    s.center = Vec3(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), base + 0.5 * h);
    s.size = Vec3(len, t, h);
    s.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  } else if (type == "box") {
    n.expectKeys({"type", "name", "center", "size", "yaw"});
    s.kind = StaticShape::Kind::Box;
    s.center = n.getVec3("center");
    s.size = n.getVec3("size");
    if ((s.size.array() <= 0).any()) n.at("size").fail("expected positive sizes");
    s.yaw = n.getDouble("yaw", 0.0);
  } else if (type == "cylinder") {
    n.expectKeys({"type", "name", "center", "radius", "height"});
    const Vec2 c = asVec2(n.at("center"));
    const double r = n.getPositive("radius");
    const double h = n.getPositive("height", default_height);
    s.kind = StaticShape::Kind::Cylinder;
    s.center = Vec3(c.x(), c.y(), 0.5 * h);
    s.size = Vec3(2 * r, 2 * r, h);
  } else {
    n.at("type").fail("unknown shape type '" + type + "' (expected wall, box or cylinder)");
  }
  return s;
}

ForestSpec parseForest(const ConfigNode& n) {
  n.expectKeys({"region", "density", "radius", "height", "min_spacing", "keep_clear", "seed"});
  ForestSpec f;
  f.enabled = true;
  const ConfigNode r = n.at("region");
  r.expectKeys({"min", "max"});
  f.region_min = asVec2(r.at("min"));
  f.region_max = asVec2(r.at("max"));
  if ((f.region_max - f.region_min).minCoeff() <= 0) r.fail("expected min < max in x and y");
  f.density_per_m2 = n.getInRange("density", 0.0, 2.0, f.density_per_m2);
  if (const std::string e = forestTreesError(f.density_per_m2, f.region_max - f.region_min);
      !e.empty())
    (n.has("density") ? n.at("density") : r).fail(e);
  readRange(n, "radius", &f.radius_min, &f.radius_max, 0.0, true);
  readRange(n, "height", &f.height_min, &f.height_max, 0.0, true);
  f.min_spacing_m = n.getNonNegative("min_spacing", f.min_spacing_m);
  f.keep_clear_m = n.getNonNegative("keep_clear", f.keep_clear_m);
  f.seed = static_cast<std::uint64_t>(n.getInt("seed", 1));
  return f;
}

LegTiming readLegTiming(const ConfigNode& parent, LegTiming fallback) {
  if (!parent.has("leg_timing")) return fallback;
  const std::string s = parent.getString("leg_timing");
  if (s == "exact") return LegTiming::Exact;
  if (s == "whole_seconds") return LegTiming::WholeSeconds;
  parent.at("leg_timing").fail("expected 'exact' or 'whole_seconds', got '" + s + "'");
}

MovingObstacleSpec parseMoving(const ConfigNode& n, int index) {
  n.expectMap();
  MovingObstacleSpec m;
  const std::string pattern = n.getString("pattern");
  m.name = n.getString("name", "person_" + std::to_string(index));
  readRange(n, "speed", &m.speed_min, &m.speed_max, 0.0, true);
  m.turn_rate_rad_s = n.getNonNegative("turn_rate_rad_s", m.turn_rate_rad_s);
  m.leg_timing = readLegTiming(n, m.leg_timing);
  m.size = n.getVec3("size", m.size);
  if ((m.size.array() <= 0).any()) n.at("size").fail("expected positive sizes");
  if (pattern == "patrol") {
    n.expectKeys(
        {"pattern", "name", "speed", "turn_rate_rad_s", "leg_timing", "size", "waypoints", "loop"});
    m.pattern = MovingObstacleSpec::Pattern::Patrol;
    for (const auto& w : boundedElements(n.at("waypoints"), limits::kMaxWaypoints, "waypoints"))
      m.waypoints.push_back(asVec2(w));
    if (m.waypoints.size() < 2) n.at("waypoints").fail("expected at least 2 waypoints");
    m.loop = n.getBool("loop", m.loop);
  } else if (pattern == "crossing") {
    n.expectKeys(
        {"pattern", "name", "speed", "turn_rate_rad_s", "leg_timing", "size", "from", "to"});
    m.pattern = MovingObstacleSpec::Pattern::Crossing;
    m.waypoints = {asVec2(n.at("from")), asVec2(n.at("to"))};
    if ((m.waypoints[1] - m.waypoints[0]).norm() <= 0) n.at("to").fail("from == to");
  } else if (pattern == "wander") {
    n.expectKeys({"pattern", "name", "speed", "turn_rate_rad_s", "leg_timing", "size", "region"});
    m.pattern = MovingObstacleSpec::Pattern::Wander;
    const ConfigNode r = n.at("region");
    r.expectKeys({"min", "max"});
    m.region_min = asVec2(r.at("min"));
    m.region_max = asVec2(r.at("max"));
    if ((m.region_max - m.region_min).minCoeff() <= 0) r.fail("expected min < max in x and y");
  } else {
    n.at("pattern").fail("unknown pattern '" + pattern + "' (expected patrol, crossing or wander)");
  }
  return m;
}

void generateForest(EnvironmentSpec& env) {
  const ForestSpec& f = env.forest;
  Rng rng(f.seed);
  const Vec2 ext = f.region_max - f.region_min;
  // Also reached from sweeps (setForestDensity), after the file was read.
  if (const std::string e = forestTreesError(f.density_per_m2, ext); !e.empty())
    throw ConfigError(env.file, 0, "forest.density", e);
  const int target = static_cast<int>(std::lround(f.density_per_m2 * ext.x() * ext.y()));
  const std::size_t fixed = env.shapes.size();
  int placed = 0;
  // Rejection sampling with a bounded number of attempts (deterministic for the seed).
  for (int attempt = 0; attempt < 200 * std::max(target, 1) && placed < target; ++attempt) {
    const double r = rng.uniform(f.radius_min, f.radius_max);
    const double h = rng.uniform(f.height_min, f.height_max);
    const Vec2 c(rng.uniform(f.region_min.x(), f.region_max.x()),
                 rng.uniform(f.region_min.y(), f.region_max.y()));
    StaticShape s;
    s.kind = StaticShape::Kind::Cylinder;
    s.center = Vec3(c.x(), c.y(), 0.5 * h);
    s.size = Vec3(2 * r, 2 * r, h);
    bool ok = true;
    for (const Vec3& g : env.goals)
      ok = ok && (Vec2(g.x(), g.y()) - c).norm() - r >= f.keep_clear_m;
    for (std::size_t i = 0; ok && i < env.shapes.size(); ++i) {
      const auto& o = env.shapes[i];
      const Vec3 probe(c.x(), c.y(), std::min(o.center.z(), 0.5 * h));
      const double gap = o.distance(probe) - r;
      ok = gap >= (i < fixed ? 0.3 : f.min_spacing_m);
    }
    if (!ok) continue;
    s.name = "tree_" + std::to_string(placed);
    env.shapes.push_back(s);
    ++placed;
  }
}

}  // namespace

void setForestDensity(EnvironmentSpec& env, double density_per_m2) {
  if (!env.forest.enabled) return;
  std::vector<StaticShape> kept;
  for (const auto& s : env.shapes)
    if (s.name.rfind("tree_", 0) != 0) kept.push_back(s);
  env.shapes = kept;
  env.forest.density_per_m2 = density_per_m2;
  generateForest(env);
}

void setObstacleSpeed(EnvironmentSpec& env, double speed_mps) {
  for (auto& m : env.moving) m.speed_min = m.speed_max = speed_mps;
}

void setObstacleTurnRate(EnvironmentSpec& env, double turn_rate_rad_s) {
  for (auto& m : env.moving) m.turn_rate_rad_s = turn_rate_rad_s;
}

void applyMovingOverride(EnvironmentSpec& env, const MovingOverride& moving) {
  for (auto& m : env.moving) {
    if (moving.speed_min) m.speed_min = *moving.speed_min;
    if (moving.speed_max) m.speed_max = *moving.speed_max;
    if (moving.turn_rate_rad_s) m.turn_rate_rad_s = *moving.turn_rate_rad_s;
    if (moving.leg_timing) m.leg_timing = *moving.leg_timing;
  }
}

const char* legTimingName(LegTiming timing) {
  return timing == LegTiming::WholeSeconds ? "whole_seconds" : "exact";
}

void setObstacleCount(EnvironmentSpec& env, int count) {
  if (count >= 0 && static_cast<std::size_t>(count) < env.moving.size())
    env.moving.resize(static_cast<std::size_t>(count));
}

EnvironmentSpec parseEnvironment(const ConfigNode& root) {
  root.expectKeys({"name", "description", "bounds", "flight_height", "start", "goals", "static",
                   "forest", "moving", "wall_height"});
  EnvironmentSpec env;
  env.file = root.file();
  env.name = root.getString("name");
  const ConfigNode b = root.at("bounds");
  b.expectKeys({"min", "max"});
  env.bounds_min = b.getVec3("min");
  env.bounds_max = b.getVec3("max");
  if ((env.bounds_max - env.bounds_min).minCoeff() <= 0) b.fail("expected min < max on every axis");
  if ((env.bounds_max - env.bounds_min).maxCoeff() > limits::kMaxWorldExtentM) {
    std::ostringstream s;
    s << "expected at most " << limits::kMaxWorldExtentM << " m from min to max on every axis";
    b.fail(s.str());
  }
  env.flight_height = root.getPositive("flight_height", env.flight_height);
  const double wall_height = root.getPositive("wall_height", 2.5);

  auto goalPoint = [&](const ConfigNode& n) {
    if (n.isSequence() && n.yaml().size() == 2) {
      const Vec2 v = asVec2(n);
      return Vec3(v.x(), v.y(), env.flight_height);
    }
    return n.asVec3();
  };
  env.goals.push_back(goalPoint(root.at("start")));
  const ConfigNode goals = root.at("goals");
  for (const auto& g : boundedElements(goals, limits::kMaxGoals, "goals"))
    env.goals.push_back(goalPoint(g));
  if (env.goals.size() < 2) goals.fail("expected at least one goal");

  if (root.has("static")) {
    int i = 0;
    for (const auto& s :
         boundedElements(root.at("static"), limits::kMaxStaticShapes, "static shapes"))
      env.shapes.push_back(parseShape(s, i++, wall_height));
  }
  if (root.has("forest")) env.forest = parseForest(root.at("forest"));
  if (root.has("moving")) {
    int i = 0;
    for (const auto& m :
         boundedElements(root.at("moving"), limits::kMaxMovingObstacles, "moving obstacles"))
      env.moving.push_back(parseMoving(m, i++));
  }
  if (env.forest.enabled) generateForest(env);

  // Validate the start and the goals against the world and the static geometry.
  const Box3 world = env.bounds();
  const ConfigNode goal_nodes[2] = {root.at("start"), goals};
  for (std::size_t i = 0; i < env.goals.size(); ++i) {
    const ConfigNode where = i == 0 ? goal_nodes[0] : goals.elements()[i - 1];
    const Vec3& g = env.goals[i];
    const std::string what = i == 0 ? std::string("start") : "goal " + std::to_string(i);
    if (!world.contains(g)) where.fail(what + " lies outside the world bounds");
    if (g.z() < 0.3) where.fail(what + " is too close to the floor (z < 0.3 m)");
    for (const auto& s : env.shapes) {
      if (s.distance(g) < 0.4)
        where.fail(what + " is inside (or within 0.4 m of) obstacle '" + s.name + "'");
    }
  }
  return env;
}

EnvironmentSpec loadEnvironment(const std::string& path) {
  return parseEnvironment(loadConfigFile(path));
}

const EnvironmentSpec& SuiteSpec::environment(const std::string& env_name) const {
  for (const auto& e : environments)
    if (e.name == env_name) return e;
  std::string names;
  for (const auto& e : environments) names += (names.empty() ? "" : ", ") + e.name;
  throw ConfigError(file, 0, "environments",
                    "no environment named '" + env_name + "' (have: " + names + ")");
}

SuiteSpec loadSuite(const std::string& path) {
  const ConfigNode root = loadConfigFile(path);
  root.expectKeys({"name", "description", "seed", "runs", "methods", "environments", "camera",
                   "episode", "moving"});
  SuiteSpec suite;
  suite.file = path;
  suite.name = root.getString("name");
  suite.seed = static_cast<std::uint64_t>(root.getIntInRange("seed", 0, 2147483647, 1));
  suite.runs = root.getIntInRange("runs", 1, limits::kMaxRuns, 1);
  if (root.has("methods"))
    for (const auto& m : root.at("methods").elements()) suite.methods.push_back(m.asString());

  if (root.has("camera")) {
    const ConfigNode c = root.at("camera");
    c.expectKeys({"width", "height", "fx", "rate_hz", "min_range", "max_range", "noise", "baseline",
                  "subpixel", "dropout", "offset"});
    CameraSpec& cam = suite.camera;
    cam.width = c.getIntInRange("width", 16, 4096, cam.width);
    cam.height = c.getIntInRange("height", 16, 4096, cam.height);
    cam.fx = c.getPositive("fx", cam.fx);
    cam.rate_hz = c.getInRange("rate_hz", 1.0, 500.0, cam.rate_hz);
    cam.min_range_m = c.getPositive("min_range", cam.min_range_m);
    cam.max_range_m = c.getPositive("max_range", cam.max_range_m);
    if (cam.max_range_m <= cam.min_range_m)
      c.at("max_range").fail("expected max_range > min_range");
    if (c.has("noise")) {
      const std::string n = c.getString("noise");
      if (n != "none" && n != "d435i")
        c.at("noise").fail("expected 'none' or 'd435i', got '" + n + "'");
      cam.noise = n == "d435i";
    }
    cam.baseline_m = c.getPositive("baseline", cam.baseline_m);
    cam.subpixel_px = c.getNonNegative("subpixel", cam.subpixel_px);
    cam.dropout_prob = c.getInRange("dropout", 0.0, 1.0, cam.dropout_prob);
    cam.offset = c.getVec3("offset", cam.offset);
  }
  if (root.has("episode")) {
    const ConfigNode e = root.at("episode");
    e.expectKeys({"time_limit", "freeze_timeout", "goal_tolerance", "vehicle", "physics_hz",
                  "odometry_hz", "start_clearance"});
    EpisodeSpec& ep = suite.episode;
    ep.time_limit_s = e.getPositive("time_limit", ep.time_limit_s);
    ep.freeze_timeout_s = e.getPositive("freeze_timeout", ep.freeze_timeout_s);
    ep.goal_tolerance_m = e.getPositive("goal_tolerance", ep.goal_tolerance_m);
    if (e.has("vehicle")) {
      const std::string v = e.getString("vehicle");
      if (v != "dynamic" && v != "ideal")
        e.at("vehicle").fail("expected 'dynamic' or 'ideal', got '" + v + "'");
      ep.ideal_vehicle = v == "ideal";
    }
    ep.physics_hz = e.getInRange("physics_hz", 50.0, 5000.0, ep.physics_hz);
    ep.odometry_hz = e.getInRange("odometry_hz", 1.0, ep.physics_hz, ep.odometry_hz);
    ep.start_clearance_m = e.getNonNegative("start_clearance", ep.start_clearance_m);
  }

  if (root.has("moving")) {
    const ConfigNode m = root.at("moving");
    m.expectMap();
    m.expectKeys({"speed", "turn_rate_rad_s", "leg_timing"});
    MovingOverride& o = suite.moving;
    if (m.has("speed")) {
      double lo = 0.0, hi = 0.0;
      readRange(m, "speed", &lo, &hi, 0.0, true);
      o.speed_min = lo;
      o.speed_max = hi;
    }
    if (m.has("turn_rate_rad_s")) o.turn_rate_rad_s = m.getNonNegative("turn_rate_rad_s", 0.0);
    if (m.has("leg_timing")) o.leg_timing = readLegTiming(m, LegTiming::Exact);
    if (o.empty()) m.fail("expected at least one of speed, turn_rate_rad_s, leg_timing");
  }

  const fs::path dir = fs::path(path).parent_path();
  const ConfigNode envs = root.at("environments");
  for (const auto& e : envs.elements()) {
    const std::string rel = e.asString();
    const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : dir / rel;
    std::error_code ec;  // e.g. a name too long for the filesystem: not there either
    if (!fs::exists(p, ec)) e.fail("environment file '" + p.string() + "' does not exist");
    EnvironmentSpec env = loadEnvironment(p.string());
    applyMovingOverride(env, suite.moving);
    for (const auto& other : suite.environments)
      if (other.name == env.name) e.fail("duplicate environment name '" + env.name + "'");
    suite.environments.push_back(std::move(env));
  }
  if (suite.environments.empty()) envs.fail("expected at least one environment");
  return suite;
}

std::uint64_t runSeed(std::uint64_t suite_seed, const std::string& env, int run) {
  return deriveSeed(deriveSeed(suite_seed, env), static_cast<std::uint64_t>(run));
}

std::uint64_t episodeSeed(std::uint64_t suite_seed, const std::string& env, int run, int goal) {
  return deriveSeed(runSeed(suite_seed, env, run), 1000 + static_cast<std::uint64_t>(goal));
}

std::vector<MovingObstacle> instantiateMovingObstacles(const EnvironmentSpec& env,
                                                       std::uint64_t run_seed,
                                                       const Vec3& drone_start,
                                                       double start_clearance_m, double horizon_s) {
  std::vector<MovingObstacle> out;
  for (std::size_t i = 0; i < env.moving.size(); ++i) {
    const MovingObstacleSpec& spec = env.moving[i];
    Rng rng(deriveSeed(run_seed, "moving_" + std::to_string(i)));
    const double speed = rng.uniform(spec.speed_min, spec.speed_max);
    const bool wander = spec.pattern == MovingObstacleSpec::Pattern::Wander;
    std::vector<Vec2> pts;
    // Random waypoints in the region, enough to cover the horizon.
    auto drawWaypoints = [&] {
      pts.clear();
      double len = 0;
      pts.emplace_back(rng.uniform(spec.region_min.x(), spec.region_max.x()),
                       rng.uniform(spec.region_min.y(), spec.region_max.y()));
      for (int k = 0; k < 10000 && len < speed * (horizon_s + 10.0); ++k) {
        const Vec2 q(rng.uniform(spec.region_min.x(), spec.region_max.x()),
                     rng.uniform(spec.region_min.y(), spec.region_max.y()));
        len += (q - pts.back()).norm();
        pts.push_back(q);
      }
    };
    if (wander) drawWaypoints();
    auto trajectory = [&](double phase) {
      if (wander)
        return ObstacleTrajectory(pts, speed, false, phase, spec.size.z(), spec.turn_rate_rad_s,
                                  spec.leg_timing);
      if (spec.loop)
        return makeLoop(spec.waypoints, speed, phase, spec.size.z(), spec.turn_rate_rad_s,
                        spec.leg_timing);
      return makePatrol(spec.waypoints, speed, phase, spec.size.z(), spec.turn_rate_rad_s,
                        spec.leg_timing);
    };
    ObstacleTrajectory traj = trajectory(0.0);
    // Random phase, redrawn (boundedly) if the obstacle would start on top of the drone. A
    // wanderer's phase only moves it up to 5 s along its waypoints, so when 32 phases all
    // start too close, its waypoints are drawn anew too (until then the last draw was kept,
    // and a person could start in contact with the drone: paper.yaml forest goal 4 run 13, a
    // collision at 0.002 s for every method). The streams of every obstacle that clears at
    // once are unchanged. Of a patrol or a loop that never clears, the farthest start is kept.
    const double need = start_clearance_m + 0.5 * spec.size.head<2>().norm();
    auto startDistance = [&](const ObstacleTrajectory& t) {
      const Vec3 p0 = t.position(0.0);
      return Vec2(p0.x() - drone_start.x(), p0.y() - drone_start.y()).norm();
    };
    bool clear = false;
    double best = -1.0;
    for (int round = 0; round < (wander ? 8 : 1) && !clear; ++round) {
      if (round > 0) drawWaypoints();
      for (int k = 0; k < 32; ++k) {
        const double phase = wander ? rng.uniform(0.0, 5.0) : rng.uniform(0.0, traj.period());
        ObstacleTrajectory t2 = trajectory(phase);
        const double d = startDistance(t2);
        if (d >= need) {
          traj = t2;
          clear = true;
          break;
        }
        if (d > best) {
          best = d;
          traj = t2;
        }
      }
    }
    out.push_back(MovingObstacle{spec.name, spec.size, traj});
  }
  return out;
}

double staticClearance(const EnvironmentSpec& env, const Vec3& p) {
  double d = 1e9;
  for (const auto& s : env.shapes) d = std::min(d, s.distance(p));
  return d;
}

}  // namespace vigo
