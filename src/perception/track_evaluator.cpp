#include "perception/track_evaluator.h"

#include <stdexcept>

namespace vigo {

TrackEvaluatorConfig TrackEvaluatorConfig::fromConfig(const ConfigNode& node) {
  TrackEvaluatorConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"match_radius_m"});
  c.match_radius_m = node.getPositive("match_radius_m", c.match_radius_m);
  return c;
}

std::vector<int> TrackEvaluator::addFrame(const std::vector<DynamicObstacle>& confirmed,
                                          const std::vector<DynamicObstacle>& truth,
                                          const std::vector<bool>& truth_in_view) {
  if (truth_in_view.size() != truth.size())
    throw std::invalid_argument("TrackEvaluator::addFrame: truth_in_view must parallel truth");
  std::vector<bool> matched_truth(truth.size(), false);
  std::vector<int> match;
  match.reserve(confirmed.size());
  for (const DynamicObstacle& c : confirmed) {
    int& best = match.emplace_back(-1);
    double best_d = cfg_.match_radius_m;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double d = (c.position - truth[i].position).norm();
      if (d <= best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      false_ids_.insert(c.id);
      continue;
    }
    const DynamicObstacle& t = truth[best];
    matched_truth[best] = true;
    sum_position_ += best_d;
    sum_velocity_ += (c.velocity - t.velocity).norm();
    sum_size_ += (c.size - t.size).cwiseAbs().mean();
    ++matched_;
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!truth_in_view[i]) continue;
    ++in_view_;
    if (matched_truth[i]) ++in_view_matched_;
  }
  return match;
}

TrackEvalResult TrackEvaluator::result() const {
  TrackEvalResult r;
  if (matched_ > 0) {
    r.position_error_m = sum_position_ / matched_;
    r.velocity_error_mps = sum_velocity_ / matched_;
    r.size_error_m = sum_size_ / matched_;
  }
  r.recall = in_view_ > 0 ? static_cast<double>(in_view_matched_) / in_view_ : 0.0;
  r.false_dynamic = static_cast<int>(false_ids_.size());
  r.matched_samples = matched_;
  r.in_view_samples = in_view_;
  r.in_view_matched = in_view_matched_;
  return r;
}

}  // namespace vigo
