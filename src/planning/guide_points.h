// Circle-based guide points (paper Sec. III-C, Alg. 2). For a run of colliding control
// points, an A* detour is searched between the run's free ends and shortcut; each colliding
// point is projected on the chord between the free ends, and a ray cast from there at angle
// n pi / N (n = 1..N-1, N = run size + 1, measured from the chord's start direction) meets
// the detour at the point's guide point. The sweep over a semicircle spreads the guide
// points over the detour in the order of the control points.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/map_view.h"
#include "planning/bspline.h"
#include "planning/cost_terms.h"
#include "planning/path_search.h"

namespace vigo {

// A run of consecutive colliding control points and the free control points around it.
struct CollisionRun {
  int first_free{-1};          // index of the free control point before the run
  int last_free{-1};           // index of the free control point after the run
  std::vector<int> colliding;  // the run, in order
};

struct GuidePointConfig {
  AstarConfig astar;
  // Planar guides: the detour and guide directions are flattened to the horizontal plane.
  bool planar{true};
  static GuidePointConfig fromConfig(const ConfigNode& node);
};

// What one assignment produced (for the optimizer and for pictures).
struct GuideAssignment {
  std::vector<GuidePair> pairs;
  std::vector<Vec3> detour;  // shortcut A* path
  int astar_iterations{0};
};

class GuidePointAssigner {
 public:
  explicit GuidePointAssigner(const GuidePointConfig& config) : config_(config) {}

  // Runs of consecutive flagged indices within [lo, hi]; the free ends lie just outside the
  // run (so they may be lo - 1 or hi + 1, the fixed boundary points).
  static std::vector<CollisionRun> findCollisionRuns(const std::vector<bool>& flagged, int lo,
                                                     int hi);

  // Alg. 2 for one run. Returns the guide pairs, or an error message (A* failure, degenerate
  // chord, free end that cannot be pushed out of the obstacles).
  std::optional<GuideAssignment> assign(const ControlPoints& points, const CollisionRun& run,
                                        const StaticMapView& map, std::string* failure) const;

 private:
  GuidePointConfig config_;
};

}  // namespace vigo
