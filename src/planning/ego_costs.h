// The cost terms of the EGO-Planner-style baseline, in the form of EGO-Planner's released
// code (shared/reference/ego-planner-notes.md sections 2.4-2.8). Like cost_terms.h, a term
// returns its cost and ADDS its gradient with respect to every control point into `grad`
// (3 x N, may be null). Where a term is identical to one of cost_terms.h it is computed by
// that one (collision hinge, jerk), so each formula lives in one place.
#pragma once

#include <vector>

#include "core/types.h"
#include "planning/bspline.h"
#include "planning/cost_terms.h"

namespace vigo {

// J_s: sum of squared jerk *differences* Q_{i+3} - 3Q_{i+2} + 3Q_{i+1} - Q_i, without the
// 1/dt^3 factor (released code; the paper adds an acceleration term that the code drops).
double egoSmoothnessCost(const ControlPoints& q, ControlPoints* grad);

// J_c: sum over {p, v} pairs of the cubic/quadratic hinge of c = clearance - (Q_i - p).v
// (c^3 up to c = clearance, then 3 s c^2 - 3 s^2 c + s^3). GuidePair carries {index, p, v}.
double egoCollisionCost(const ControlPoints& q, const std::vector<GuidePair>& pairs,
                        double clearance, ControlPoints* grad);

// J_d: per-axis quadratic hinge on the velocity control points beyond v_max, scaled by
// 1/dt^2 to match the acceleration term, plus the hinge on acceleration control points
// beyond a_max (the code's active branch; no jerk term).
double egoFeasibilityCost(const ControlPoints& q, double dt, double v_max, double a_max,
                          ControlPoints* grad);

// J_f (refine phase): anisotropic distance of the knot points (Q_{i-1} + 4Q_i + Q_{i+1})/6
// to reference points ref[i-1], for i = 2..N-3: axial error^2 / a2 + radial error^2 / b2,
// the axis being the reference tangent ref[i] - ref[i-2]. ref has N - 2 points.
double egoFittingCost(const ControlPoints& q, const std::vector<Vec3>& ref, double a2, double b2,
                      ControlPoints* grad);

}  // namespace vigo
