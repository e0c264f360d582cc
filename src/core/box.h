// Signed distance from a point to a box's surface (negative inside), for the box as it
// stands (Box3: axis-aligned) or turned about z around its centre (walls). The one statement
// of it: the episode's clearances, the truth-versus-perception facts and the scenario's
// static shapes all measure with it.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace vigo {

// `offset`: the point relative to the box centre, in the box's own frame.
inline double boxSignedDistanceFromCenter(const Vec3& offset, const Vec3& size) {
  const Vec3 q = offset.cwiseAbs() - 0.5 * size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

inline double signedDistance(const Box3& box, const Vec3& p) {
  return boxSignedDistanceFromCenter(p - box.center, box.size);
}

// The box turned by `yaw` about z around its centre.
inline double signedDistance(const Box3& box, double yaw, const Vec3& p) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vec3 d = p - box.center;
  return boxSignedDistanceFromCenter(Vec3(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()),
                                     box.size);
}

}  // namespace vigo
