#include "planning/ego_costs.h"

#include <cmath>

namespace vigo {

double egoSmoothnessCost(const ControlPoints& q, ControlPoints* grad) {
  // With a unit knot interval the shared jerk term is exactly the code's unscaled sum.
  return smoothnessCost(q, 1.0, grad);
}

double egoCollisionCost(const ControlPoints& q, const std::vector<GuidePair>& pairs,
                        double clearance, ControlPoints* grad) {
  // d_ij = (Q_i - p_ij).v_ij; the shared guide cost is the same hinge of clearance - d_ij.
  return staticGuideCost(q, pairs, clearance, grad);
}

double egoFeasibilityCost(const ControlPoints& q, double dt, double v_max, double a_max,
                          ControlPoints* grad) {
  const Eigen::Index n = q.cols();
  if (n < 3 || !(dt > 0.0)) return 0.0;
  const double inv_dt = 1.0 / dt, inv_dt2 = inv_dt * inv_dt;
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Vec3 v = (q.col(i + 1) - q.col(i)) * inv_dt;
    for (int r = 0; r < 3; ++r) {
      const double excess = std::abs(v[r]) - v_max;
      if (excess <= 0.0) continue;
      cost += excess * excess * inv_dt2;
      if (grad != nullptr) {
        const double g = 2.0 * excess * inv_dt2 * (v[r] > 0.0 ? 1.0 : -1.0) * inv_dt;
        (*grad)(r, i + 1) += g;
        (*grad)(r, i) -= g;
      }
    }
  }
  for (Eigen::Index i = 0; i + 2 < n; ++i) {
    const Vec3 a = (q.col(i + 2) - 2.0 * q.col(i + 1) + q.col(i)) * inv_dt2;
    for (int r = 0; r < 3; ++r) {
      const double excess = std::abs(a[r]) - a_max;
      if (excess <= 0.0) continue;
      cost += excess * excess;
      if (grad != nullptr) {
        const double g = 2.0 * excess * (a[r] > 0.0 ? 1.0 : -1.0) * inv_dt2;
        (*grad)(r, i + 2) += g;
        (*grad)(r, i + 1) -= 2.0 * g;
        (*grad)(r, i) += g;
      }
    }
  }
  return cost;
}

double egoFittingCost(const ControlPoints& q, const std::vector<Vec3>& ref, double a2, double b2,
                      ControlPoints* grad) {
  const Eigen::Index n = q.cols();
  if (n < 6 || static_cast<Eigen::Index>(ref.size()) != n - 2 || !(a2 > 0.0) || !(b2 > 0.0))
    return 0.0;
  double cost = 0.0;
  for (Eigen::Index i = 2; i <= n - 3; ++i) {
    const Vec3 x =
        (q.col(i - 1) + 4.0 * q.col(i) + q.col(i + 1)) / 6.0 - ref[static_cast<std::size_t>(i - 1)];
    const Vec3 tangent = ref[static_cast<std::size_t>(i)] - ref[static_cast<std::size_t>(i - 2)];
    const double len = tangent.norm();
    Vec3 gx;
    if (len < 1e-9) {
      // No direction (the reference is at rest here): the radial weight applies everywhere.
      cost += x.squaredNorm() / b2;
      gx = 2.0 * x / b2;
    } else {
      const Vec3 t = tangent / len;
      const double axial = x.dot(t);
      const Vec3 radial = x - axial * t;
      cost += axial * axial / a2 + radial.squaredNorm() / b2;
      gx = 2.0 * axial / a2 * t + 2.0 * radial / b2;
    }
    if (grad != nullptr) {
      grad->col(i - 1) += gx / 6.0;
      grad->col(i) += gx * (4.0 / 6.0);
      grad->col(i + 1) += gx / 6.0;
    }
  }
  return cost;
}

}  // namespace vigo
