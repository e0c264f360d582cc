// The planner interface of the lockstep loop. Every method (ViGO, the EGO-style planner,
// the ablations, the straight-line follower) sits behind it and is configured by data.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/map_view.h"
#include "core/types.h"
#include "planning/bspline.h"

namespace vigo {

// What the planner sees at each tick (odometry rate, 100 Hz by default).
struct PlannerInput {
  double time_s{0.0};
  VehicleState state;                      // odometry
  const StaticMapView* map{nullptr};       // static map from perception (never null)
  std::vector<DynamicObstacle> obstacles;  // moving obstacles from perception
  Vec3 goal{Vec3::Zero()};                 // episode goal
  // Moving tracks cut by the view's side that perception does not report (Perception::
  // sideCutMovers). Only VigoPlanner reads them, and only with keys that vigo_plus leaves off
  // (keep_side_cut_in_view turns the heading toward them, avoid_side_cut_movers adds them to
  // the obstacles it plans against). Not in recorded problems: the heading is not replayed,
  // and the obstacles a plan was made against are recorded as such.
  std::vector<DynamicObstacle> side_cut_movers;
  // The cameras' views, for a planner that keeps track of where it has looked (VigoPlanner's
  // threat_look_deg): each camera's yaw on the body (rad, counter-clockwise from the forward
  // one) and their horizontal half angle (rad; 0: not given, as in recorded problems and most
  // tests). Like side_cut_movers, not in recorded problems.
  std::vector<double> view_yaws_rad;
  double view_half_angle_rad{0.0};
};

// Counters that the benchmark stores per episode.
struct PlannerStats {
  int replans{0};                    // planning calls
  int failures{0};                   // planning calls that returned no trajectory
  std::vector<double> plan_wall_ms;  // wall time of each planning call (timings only)
};

// What tools (pictures, the problem recorder) may see of a planner beyond its setpoints;
// empty for a planner that has none of it. A copy: reading it never changes the planner.
struct PlannerDiagnostics {
  struct Guide {
    Vec3 point{Vec3::Zero()};
    Vec3 direction{Vec3::UnitX()};
  };
  std::vector<Guide> guides;  // guide points of the last planning call
  // The shape the planner's dynamic cost gives each moving obstacle: a cone from the safe
  // circle (radius margin_m) shrinking over horizon_s (0: the current circle only).
  struct Cone {
    double horizon_s{0.0};
    double margin_m{0.0};
    // The margin of the circle the region ends in at the prediction (RecedingHorizonParams::
    // shape): none for the paper's cone (a point), margin_m for the tube, the check's
    // collision margin for the frustum.
    std::optional<double> end_margin_m;
  };
  std::optional<Cone> cone;
  // The last planning call as a replay must give it, and what it produced.
  struct Call {
    BsplineState start;  // the state it planned from
    double start_yaw{0.0};
    std::vector<DynamicObstacle> obstacles;  // the moving obstacles it planned against
    bool success{false};
    ControlPoints trajectory;  // control points of the trajectory flown now (none: 0 columns)
  };
  std::optional<Call> last_call;
};

class Planner {
 public:
  virtual ~Planner() = default;
  // Start of an episode: start state and goal. Clears all internal state.
  virtual void reset(const VehicleState& start, const Vec3& goal) = 0;
  // One tick: the planner decides itself whether to replan at this time.
  virtual void tick(const PlannerInput& input) = 0;
  // The setpoint to track at time t, or nothing when the planner has no valid trajectory
  // (the loop then holds position; holding too long is a freeze).
  virtual std::optional<Setpoint> setpoint(double time_s) const = 0;
  virtual const PlannerStats& stats() const = 0;
  // Sampled current trajectory, for pictures and debugging (may be empty).
  virtual std::vector<Vec3> currentTrajectory() const { return {}; }
  // Why the last planning call failed, if it did.
  virtual std::string lastFailure() const { return {}; }
  virtual PlannerDiagnostics diagnostics() const { return {}; }
};

}  // namespace vigo
