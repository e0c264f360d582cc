// The four cost terms of the ViGO objective (paper Eqn. 2) with their analytic gradients.
// Each term lives here once; every planner that needs it calls these functions. A term
// returns its cost and ADDS its gradient with respect to every control point into `grad`
// (3 x N, same shape as the control points); `grad` may be null when only the cost is needed.
#pragma once

#include <vector>

#include "core/types.h"
#include "planning/bspline.h"

namespace vigo {

// C_control (paper Eqn. 4): per-axis quadratic hinge on the velocity and acceleration
// control points beyond v_max / a_max, normalised by v_max^2 and a_max^2 (the paper's unit
// normalisation factors lambda_vel, lambda_acc) so that the term is dimensionless.
double controlLimitCost(const ControlPoints& p, double dt, double v_max, double a_max,
                        ControlPoints* grad);

// C_smooth (paper Eqn. 5): sum of squared jerk control points J_i (physical units, m/s^3).
// Follows the paper; the released code drops the 1/dt^3 factor.
double smoothnessCost(const ControlPoints& p, double dt, ControlPoints* grad);

// One guide point of a colliding control point (paper Sec. III-C): the point on the
// collision-free detour and the unit direction from the control point to it (fixed when the
// pair is made, from the control point's position at that time).
struct GuidePair {
  int index{-1};
  Vec3 point{Vec3::Zero()};
  Vec3 direction{Vec3::UnitX()};
};

// Shape of the guide penalty as a function of the violation e = d_safe - signDist.
enum class GuidePenaltyShape {
  // max(e, 0)^3 everywhere: the paper's Eqn. 6.
  kCubic,
  // e^3 up to e = d_safe, then the C1 quadratic continuation 3 d e^2 - 3 d^2 e + d^3, so that
  // far-away points get a gentler push (the released ViGO code and EGO-Planner, reference
  // notes 5.4; in ViGO an option of ours, vigo_plus).
  kCubicQuadratic,
};

// Penalty of the guide constraint: 0 for e <= 0, else as `shape` says.
double guidePenalty(double e, double d_safe, double* de_grad,
                    GuidePenaltyShape shape = GuidePenaltyShape::kCubicQuadratic);

// C_static (paper Eqn. 6): sum over guide pairs of penalty(d_safe - (P_i - guide) . v).
double staticGuideCost(const ControlPoints& p, const std::vector<GuidePair>& pairs, double d_safe,
                       ControlPoints* grad,
                       GuidePenaltyShape shape = GuidePenaltyShape::kCubicQuadratic);

// How an obstacle's horizontal size enters its safe radius (r = this + safety distance).
enum class ObstacleRadius {
  kMinHalfWidth,  // min(w_x, w_y) / 2: the ICRA-era released code
  kHalfDiagonal,  // |(w_x, w_y)| / 2: the circle around the whole footprint (later code)
};
double obstacleRadius(const DynamicObstacle& o, ObstacleRadius form);

// The unsafe region of one moving obstacle (RecedingHorizonParams::shape).
enum class FieldShape {
  kCone,     // the paper's: the safe circle at O_0 and its tangents to the point O_k
  kTube,     // ours (the released field's shape): the full safe radius along O_0 O_k
  kFrustum,  // ours: the safe circle at O_0 and the end circle of end_margin_m at O_k
};

// Parameters of the receding-horizon distance field (paper Sec. III-D).
struct RecedingHorizonParams {
  double prediction_horizon_s{2.0};  // T: apex O_k = O_0 + T v
  double safety_distance_m{1.0};     // d_dyn, added to the obstacle radius
  ObstacleRadius radius{ObstacleRadius::kMinHalfWidth};
  bool use_prediction{true};  // false: circle at the current position only (w/o RH)
  // Ours: the field acts only on points within the obstacle's height plus this margin above
  // and below. false: planar, every height (the paper's 2D circles, the released code).
  bool vertical_band{false};
  double vertical_margin_m{0.5};
  // With use_prediction. kCone (the paper's): the radius shrinks to 0 at O_k.
  // kTube (ours): the full safe radius r along the whole prediction, the hull of two equal
  // circles. This is the field the released code builds: its discs' margin d_n = (1 - f n/N)
  // d_dyn uses an integer n/N, so every disc but the last has the full margin (reference notes,
  // J_dyn); the released code sums a penalty per disc, the tube takes the union. Just ahead of a
  // walking person the cone leaves little room; a plan crossing there meets the person at the
  // margin.
  // kFrustum (ours): the hull of the safe circle at O_0 and, at O_k, the circle of the obstacle
  // radius plus end_margin_m (the plan check's collision margin): the margin for an unsure
  // prediction shrinks with time, the bodies of the person and the drone do not. A walker slower
  // than r / T (the cone's apex inside its circle: no reach ahead at all) still reaches ahead by
  // T |v| plus its end radius; a fast one gets a band narrower than the tube.
  FieldShape shape{FieldShape::kCone};
  double end_margin_m{0.0};  // kFrustum only
};

// The receding-horizon distance field of a set of moving obstacles. For each obstacle the
// unsafe region is the convex hull of the circle of safe radius r around its current
// position O_0 and the apex O_k (the union of circles whose radius shrinks linearly from r
// to 0 along the linear prediction). Penetration depth dd (positive inside):
//   case 1 (circular sector behind the tangent points A, B): dd = r - |P - O_0|
//   case 2 (polygon A O_0 B O_k): dd = distance from P to the tangent line on P's side.
// Planar: only x, y are used and the z gradient is zero.
// The paper's linearly shrinking cone; the released code's integer division n/N makes the
// radius constant except at the last sample (a tube), which the paper's methods do not
// reproduce (FieldShape::kTube is ours, off: r minus the distance to the segment O_0 O_k). The
// frustum is the hull of the safe circle at O_0 and the end circle at O_k, with their common
// tangents.
class RecedingHorizonField {
 public:
  RecedingHorizonField() = default;
  RecedingHorizonField(const std::vector<DynamicObstacle>& obstacles,
                       const RecedingHorizonParams& params);

  bool empty() const { return shapes_.empty(); }
  std::size_t size() const { return shapes_.size(); }
  // Penetration depth of point p into obstacle k's region, with its gradient (may be null).
  double penetration(std::size_t k, const Vec3& p, Vec3* grad) const;
  // Sum over obstacles of max(dd, 0)^3 at one point; adds its gradient into *grad.
  double pointCost(const Vec3& p, Vec3* grad) const;
  // C_dynamic (paper Eqn. 9): pointCost over the control points with indices [first, last].
  double cost(const ControlPoints& p, int first, int last, ControlPoints* grad) const;

 private:
  struct Shape {
    Vec2 center{Vec2::Zero()};
    double radius{0.0};
    bool cone{false};          // apex outside the circle
    double length{0.0};        // kTube: |O_k - O_0| (0: the circle alone)
    bool frustum{false};       // kFrustum: the hull of this circle and the end circle
    double end_radius{0.0};    // frustum: the radius at O_k
    double end_offset{0.0};    // frustum: |O_k - O_0|
    Vec2 axis{Vec2::UnitX()};  // unit O_0 -> O_k
    Vec2 normal{Vec2::UnitY()};
    double cos_phi{1.0};  // phi: angle at O_0 between the axis and the tangent point
    double sin_phi{0.0};
    double z_lo{0.0}, z_hi{0.0};
  };
  std::vector<Shape> shapes_;
};

}  // namespace vigo
