#include "planning/cost_terms.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigo {

namespace {
// Quadratic hinge of one component beyond +-limit; returns cost, writes d cost / d c.
double hinge(double c, double limit, double inv_norm, double* dc) {
  if (c > limit) {
    *dc = 2.0 * (c - limit) * inv_norm;
    return (c - limit) * (c - limit) * inv_norm;
  }
  if (c < -limit) {
    *dc = 2.0 * (c + limit) * inv_norm;
    return (c + limit) * (c + limit) * inv_norm;
  }
  *dc = 0.0;
  return 0.0;
}
}  // namespace

double controlLimitCost(const ControlPoints& p, double dt, double v_max, double a_max,
                        ControlPoints* grad) {
  const Eigen::Index n = p.cols();
  if (n < 3 || !(dt > 0.0) || !(v_max > 0.0) || !(a_max > 0.0)) return 0.0;
  const double inv_dt = 1.0 / dt, inv_dt2 = inv_dt * inv_dt;
  const double inv_v2 = 1.0 / (v_max * v_max), inv_a2 = 1.0 / (a_max * a_max);
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Vec3 v = (p.col(i + 1) - p.col(i)) * inv_dt;
    for (int d = 0; d < 3; ++d) {
      double dc;
      cost += hinge(v[d], v_max, inv_v2, &dc);
      if (grad != nullptr && dc != 0.0) {
        (*grad)(d, i + 1) += dc * inv_dt;
        (*grad)(d, i) -= dc * inv_dt;
      }
    }
  }
  for (Eigen::Index i = 0; i + 2 < n; ++i) {
    const Vec3 a = (p.col(i + 2) - 2.0 * p.col(i + 1) + p.col(i)) * inv_dt2;
    for (int d = 0; d < 3; ++d) {
      double dc;
      cost += hinge(a[d], a_max, inv_a2, &dc);
      if (grad != nullptr && dc != 0.0) {
        (*grad)(d, i + 2) += dc * inv_dt2;
        (*grad)(d, i + 1) -= 2.0 * dc * inv_dt2;
        (*grad)(d, i) += dc * inv_dt2;
      }
    }
  }
  return cost;
}

double smoothnessCost(const ControlPoints& p, double dt, ControlPoints* grad) {
  const Eigen::Index n = p.cols();
  if (n < 4 || !(dt > 0.0)) return 0.0;
  const double inv_dt3 = 1.0 / (dt * dt * dt);
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 3 < n; ++i) {
    const Vec3 j = (p.col(i + 3) - 3.0 * p.col(i + 2) + 3.0 * p.col(i + 1) - p.col(i)) * inv_dt3;
    cost += j.squaredNorm();
    if (grad != nullptr) {
      const Vec3 g = 2.0 * j * inv_dt3;
      grad->col(i + 3) += g;
      grad->col(i + 2) -= 3.0 * g;
      grad->col(i + 1) += 3.0 * g;
      grad->col(i) -= g;
    }
  }
  return cost;
}

double guidePenalty(double e, double d_safe, double* de_grad, GuidePenaltyShape shape) {
  if (e <= 0.0) {
    *de_grad = 0.0;
    return 0.0;
  }
  if (e <= d_safe || shape == GuidePenaltyShape::kCubic) {
    *de_grad = 3.0 * e * e;
    return e * e * e;
  }
  *de_grad = 6.0 * d_safe * e - 3.0 * d_safe * d_safe;
  return 3.0 * d_safe * e * e - 3.0 * d_safe * d_safe * e + d_safe * d_safe * d_safe;
}

double staticGuideCost(const ControlPoints& p, const std::vector<GuidePair>& pairs, double d_safe,
                       ControlPoints* grad, GuidePenaltyShape shape) {
  double cost = 0.0;
  for (const GuidePair& g : pairs) {
    if (g.index < 0 || g.index >= p.cols()) continue;
    // signDist > 0 once the control point has passed its guide point along the guide
    // direction (outside the obstacle), < 0 while it is still on the obstacle side.
    const double sign_dist = (p.col(g.index) - g.point).dot(g.direction);
    double dc_de;
    cost += guidePenalty(d_safe - sign_dist, d_safe, &dc_de, shape);
    if (grad != nullptr && dc_de != 0.0) grad->col(g.index) -= dc_de * g.direction;
  }
  return cost;
}

double obstacleRadius(const DynamicObstacle& o, ObstacleRadius form) {
  return form == ObstacleRadius::kHalfDiagonal ? 0.5 * o.size.head<2>().norm()
                                               : 0.5 * std::min(o.size.x(), o.size.y());
}

RecedingHorizonField::RecedingHorizonField(const std::vector<DynamicObstacle>& obstacles,
                                           const RecedingHorizonParams& params) {
  shapes_.reserve(obstacles.size());
  for (const DynamicObstacle& o : obstacles) {
    Shape s;
    s.center = o.position.head<2>();
    s.radius = obstacleRadius(o, params.radius) + params.safety_distance_m;
    if (params.vertical_band) {
      s.z_lo = o.position.z() - 0.5 * o.size.z() - params.vertical_margin_m;
      s.z_hi = o.position.z() + 0.5 * o.size.z() + params.vertical_margin_m;
    } else {
      s.z_lo = -std::numeric_limits<double>::infinity();
      s.z_hi = std::numeric_limits<double>::infinity();
    }
    if (!(s.radius > 0.0)) continue;
    const Vec2 reach = o.velocity.head<2>() * params.prediction_horizon_s;
    const double len = reach.norm();
    // The apex must lie outside the circle for tangent lines to exist; otherwise the hull
    // is the circle itself (also the "w/o RH" ablation).
    if (params.use_prediction && params.shape == FieldShape::kTube && len > 1e-12) {
      s.axis = reach / len;
      s.length = len;
    } else if (params.use_prediction && params.shape == FieldShape::kFrustum) {
      const double end = std::min(s.radius, obstacleRadius(o, params.radius) + params.end_margin_m);
      // The end circle must reach out of the safe circle for tangent lines to exist.
      if (len + end > s.radius * (1.0 + 1e-9) && len > 1e-12) {
        s.frustum = true;
        s.axis = reach / len;
        s.normal = Vec2(-s.axis.y(), s.axis.x());
        s.end_radius = end;
        s.end_offset = len;
        s.cos_phi = (s.radius - end) / len;  // the tangent points' angle from the axis
        s.sin_phi = std::sqrt(std::max(0.0, 1.0 - s.cos_phi * s.cos_phi));
      }
    } else if (params.use_prediction && params.shape == FieldShape::kCone &&
               len > s.radius * (1.0 + 1e-9)) {
      s.cone = true;
      s.axis = reach / len;
      s.normal = Vec2(-s.axis.y(), s.axis.x());
      s.cos_phi = s.radius / len;
      s.sin_phi = std::sqrt(std::max(0.0, 1.0 - s.cos_phi * s.cos_phi));
    }
    shapes_.push_back(s);
  }
}

double RecedingHorizonField::penetration(std::size_t k, const Vec3& p, Vec3* grad) const {
  const Shape& s = shapes_[k];
  if (grad != nullptr) grad->setZero();
  if (p.z() < s.z_lo || p.z() > s.z_hi) return -s.radius;
  Vec2 q = p.head<2>() - s.center;
  // The tube: measured from the nearest point of the segment O_0 O_k.
  if (s.length > 0.0) q -= std::clamp(q.dot(s.axis), 0.0, s.length) * s.axis;
  const double dist = q.norm();
  if (s.frustum) {
    // Beyond the end circle's tangent points (as seen from O_k): the end circle. Within the
    // safe circle's tangent sector and not there: the tangent line on the point's side, whose
    // outward normal (the radius to both tangent points) is nb. Else the safe circle.
    const Vec2 qe = q - s.end_offset * s.axis;
    const double de = qe.norm();
    if (qe.dot(s.axis) >= de * s.cos_phi) {
      if (grad != nullptr && de > 1e-12) grad->head<2>() = -qe / de;
      return s.end_radius - de;
    }
    if (q.dot(s.axis) >= dist * s.cos_phi) {
      const double side = q.dot(s.normal) >= 0.0 ? 1.0 : -1.0;
      const Vec2 nb = s.cos_phi * s.axis + side * s.sin_phi * s.normal;
      if (grad != nullptr) grad->head<2>() = -nb;
      return s.radius - q.dot(nb);
    }
  }
  if (s.cone) {
    const double x = q.dot(s.axis), y = q.dot(s.normal);
    // Inside the angular sector A O_0 B (|angle| <= phi): case 2, distance to the tangent
    // line B O_k (or A O_k), whose outward normal is the radius O_0 -> B.
    if (x >= dist * s.cos_phi) {
      const double side = y >= 0.0 ? 1.0 : -1.0;
      const Vec2 nb = s.cos_phi * s.axis + side * s.sin_phi * s.normal;
      if (grad != nullptr) grad->head<2>() = -nb;
      return s.radius - q.dot(nb);
    }
  }
  // Case 1: the circular sector behind the tangent points (or the whole circle).
  if (grad != nullptr && dist > 1e-12) grad->head<2>() = -q / dist;
  return s.radius - dist;
}

double RecedingHorizonField::pointCost(const Vec3& p, Vec3* grad) const {
  double cost = 0.0;
  Vec3 g;
  for (std::size_t k = 0; k < shapes_.size(); ++k) {
    const double dd = penetration(k, p, grad != nullptr ? &g : nullptr);
    if (dd <= 0.0) continue;
    cost += dd * dd * dd;
    if (grad != nullptr) *grad += 3.0 * dd * dd * g;
  }
  return cost;
}

double RecedingHorizonField::cost(const ControlPoints& p, int first, int last,
                                  ControlPoints* grad) const {
  if (shapes_.empty()) return 0.0;
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(p.cols()) - 1);
  double cost = 0.0;
  for (int i = first; i <= last; ++i) {
    Vec3 g = Vec3::Zero();
    cost += pointCost(p.col(i), grad != nullptr ? &g : nullptr);
    if (grad != nullptr) grad->col(i) += g;
  }
  return cost;
}

}  // namespace vigo
