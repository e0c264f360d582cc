#include "planning/guide_points.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigo {

GuidePointConfig GuidePointConfig::fromConfig(const ConfigNode& node) {
  GuidePointConfig c;
  c.astar = AstarConfig::fromConfig(node);
  return c;
}

std::vector<CollisionRun> GuidePointAssigner::findCollisionRuns(const std::vector<bool>& flagged,
                                                                int lo, int hi) {
  std::vector<CollisionRun> runs;
  const int n = static_cast<int>(flagged.size());
  lo = std::max(lo, 1);
  hi = std::min(hi, n - 2);
  int i = lo;
  while (i <= hi) {
    if (!flagged[static_cast<std::size_t>(i)]) {
      ++i;
      continue;
    }
    CollisionRun run;
    run.first_free = i - 1;
    while (i <= hi && flagged[static_cast<std::size_t>(i)]) run.colliding.push_back(i++);
    run.last_free = i;
    runs.push_back(std::move(run));
  }
  return runs;
}

namespace {

// Step from `from` toward `to` at map resolution until the point is inflated-free.
std::optional<Vec3> pushOut(const Vec3& from, const Vec3& to, const StaticMapView& map) {
  if (!map.isInflatedOccupied(from)) return from;
  const double len = (to - from).norm();
  const double res = map.resolution();
  const int steps = static_cast<int>(std::ceil(len / res));
  for (int s = 1; s < steps; ++s) {
    const Vec3 p = from + (to - from) * (static_cast<double>(s) / steps);
    if (!map.isInflatedOccupied(p)) return p;
  }
  return std::nullopt;
}

}  // namespace

std::optional<GuideAssignment> GuidePointAssigner::assign(const ControlPoints& points,
                                                          const CollisionRun& run,
                                                          const StaticMapView& map,
                                                          std::string* failure) const {
  auto fail = [&](const std::string& why) -> std::optional<GuideAssignment> {
    if (failure != nullptr) *failure = why;
    return std::nullopt;
  };
  if (run.colliding.empty() || run.first_free < 0 || run.last_free >= points.cols())
    return fail("guide points: empty or malformed collision run");
  Vec3 a = points.col(run.first_free), b = points.col(run.last_free);
  if (config_.planar) b.z() = a.z();
  // A free end can sit inside the inflation (e.g. the start, right next to a wall):
  // search from the first free point on the chord instead.
  const auto a_free = pushOut(a, b, map);
  const auto b_free = pushOut(b, a, map);
  if (!a_free || !b_free) return fail("guide points: no free point on the chord of the run");
  a = *a_free;
  b = *b_free;

  AstarConfig astar_config = config_.astar;
  astar_config.planar = config_.planar;
  const AstarResult astar = OccupancyAstar(astar_config).search(a, b, map);
  if (!astar.ok) return fail(astar.failure);

  GuideAssignment out;
  out.astar_iterations = astar.iterations;
  out.detour = shortcutPath(astar.path, map);

  // The chord L between the detour's end points and the plane (e, n) of the detour.
  const Vec3 s = out.detour.front(), g = out.detour.back();
  const double chord = (g - s).norm();
  if (chord < 1e-6) return fail("guide points: degenerate chord between the free ends");
  const Vec3 e = (g - s) / chord;
  Vec3 n = Vec3::Zero();
  double max_off = 0.0;
  for (const Vec3& q : out.detour) {
    const Vec3 perp = (q - s) - (q - s).dot(e) * e;
    if (perp.norm() > max_off) {
      max_off = perp.norm();
      n = perp / max_off;
    }
  }
  const bool straight = max_off < 1e-3;

  const int big_n = static_cast<int>(run.colliding.size()) + 1;
  for (int k = 1; k < big_n; ++k) {
    const int idx = run.colliding[static_cast<std::size_t>(k - 1)];
    const Vec3 c = points.col(idx);
    const double x0 = std::clamp((c - s).dot(e), 0.0, chord);
    Vec3 guide = s + x0 * e;
    if (!straight) {
      // Ray at theta from the projection, measured from the direction back to the chord
      // start: theta near 0 hits the detour near its start, near pi near its end.
      const double theta = M_PI * k / big_n;
      const Vec2 dir(-std::cos(theta), std::sin(theta));
      double best_t = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j + 1 < out.detour.size(); ++j) {
        const Vec3 &p0 = out.detour[j], &p1 = out.detour[j + 1];
        const Vec2 q0((p0 - s).dot(e) - x0, (p0 - s).dot(n));
        const Vec2 q1((p1 - s).dot(e) - x0, (p1 - s).dot(n));
        const Vec2 seg = q1 - q0;
        // Solve t dir = q0 + u seg for ray parameter t > 0 and u in [0, 1].
        const double den = dir.x() * (-seg.y()) - dir.y() * (-seg.x());
        if (std::abs(den) < 1e-12) continue;
        const double t = (q0.x() * (-seg.y()) - q0.y() * (-seg.x())) / den;
        const double u = (dir.x() * q0.y() - dir.y() * q0.x()) / den;
        if (t > 1e-9 && u >= 0.0 && u <= 1.0 && t < best_t) {
          best_t = t;
          guide = p0 + u * (p1 - p0);
        }
      }
      // The detour joins both chord ends, so the ray always meets it; if rounding lets it
      // slip through a vertex, the detour vertex nearest in angle is used instead.
      if (!std::isfinite(best_t)) {
        double best_err = std::numeric_limits<double>::infinity();
        for (const Vec3& q : out.detour) {
          const Vec2 v((q - s).dot(e) - x0, (q - s).dot(n));
          if (v.norm() < 1e-9) continue;
          const double err = std::abs(std::atan2(v.y(), -v.x()) - theta);
          if (err < best_err) {
            best_err = err;
            guide = q;
          }
        }
      }
    }
    if (config_.planar) guide.z() = c.z();
    Vec3 dir = guide - c;
    if (config_.planar) dir.z() = 0.0;
    const double len = dir.norm();
    if (len < 1e-6) continue;  // already on the detour: nothing to pull toward
    out.pairs.push_back(GuidePair{idx, guide, dir / len});
  }
  return out;
}

}  // namespace vigo
