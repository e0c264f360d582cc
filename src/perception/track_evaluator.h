// Evaluation of dynamic-obstacle tracking against ground truth (the paper's Table I: position,
// velocity and size errors of tracked moving obstacles), plus recall and false dynamics.
#pragma once

#include <set>
#include <vector>

#include "core/config.h"
#include "core/types.h"

namespace vigo {

struct TrackEvaluatorConfig {
  double match_radius_m{1.0};  // a track matches the nearest true obstacle within this distance

  static TrackEvaluatorConfig fromConfig(const ConfigNode& node);
};

struct TrackEvalResult {
  double position_error_m{0.0};    // mean 3D distance between matched centres
  double velocity_error_mps{0.0};  // mean norm of the velocity difference
  double size_error_m{0.0};        // mean absolute size difference, averaged over the 3 axes
  double recall{0.0};    // matched in-view true obstacles / in-view true obstacles, over frames
  int false_dynamic{0};  // distinct track ids that once matched no true moving obstacle
  // Counts behind the means (for merging and for reporting).
  long matched_samples{0};
  long in_view_samples{0};
  long in_view_matched{0};
};

class TrackEvaluator {
 public:
  explicit TrackEvaluator(const TrackEvaluatorConfig& config = {}) : cfg_(config) {}

  // One frame: the confirmed dynamic obstacles, the true moving obstacles and, parallel to
  // them, whether each true one is in the camera view. Returns, parallel to `confirmed`, the
  // index of the true obstacle each one matched (-1: none, a false dynamic).
  std::vector<int> addFrame(const std::vector<DynamicObstacle>& confirmed,
                            const std::vector<DynamicObstacle>& truth,
                            const std::vector<bool>& truth_in_view);

  TrackEvalResult result() const;

 private:
  TrackEvaluatorConfig cfg_;
  double sum_position_{0.0}, sum_velocity_{0.0}, sum_size_{0.0};
  long matched_{0}, in_view_{0}, in_view_matched_{0};
  std::set<int> false_ids_;
};

}  // namespace vigo
