#include "bench/track_eval.h"

#include <cmath>

namespace vigo {

std::vector<bool> obstaclesInView(const DepthFrame& frame, const std::vector<DynamicObstacle>& truth,
                                  double range_m) {
  std::vector<bool> out;
  const CameraIntrinsics& k = frame.intrinsics;
  const Iso3 cam_T_world = frame.world_T_camera.inverse();
  for (const auto& o : truth) {
    const Vec3 p = cam_T_world * o.position;
    bool visible = false;
    if (p.z() > 0.2 && p.z() < range_m) {
      const int u = static_cast<int>(std::lround(k.cx + k.fx * p.x() / p.z()));
      const int v = static_cast<int>(std::lround(k.cy + k.fy * p.y() / p.z()));
      if (u >= 0 && u < k.width && v >= 0 && v < k.height) {
        const float z = frame.at(u, v);
        // The pixel sees the obstacle's front face (within its half depth) or nothing closer.
        visible = z > 0.0f && z > p.z() - 0.5 * o.size.head<2>().norm() - 0.3;
      }
    }
    out.push_back(visible);
  }
  return out;
}

namespace {
// Pools two evaluations: means weighted by their sample counts, false tracks added (track ids
// restart in every episode, so distinct ids are counted per episode).
TrackEvalResult pool(const TrackEvalResult& a, const TrackEvalResult& b) {
  TrackEvalResult r;
  r.matched_samples = a.matched_samples + b.matched_samples;
  r.in_view_samples = a.in_view_samples + b.in_view_samples;
  r.in_view_matched = a.in_view_matched + b.in_view_matched;
  const double n = static_cast<double>(r.matched_samples);
  if (n > 0) {
    r.position_error_m = (a.position_error_m * a.matched_samples + b.position_error_m * b.matched_samples) / n;
    r.velocity_error_mps = (a.velocity_error_mps * a.matched_samples + b.velocity_error_mps * b.matched_samples) / n;
    r.size_error_m = (a.size_error_m * a.matched_samples + b.size_error_m * b.matched_samples) / n;
  }
  r.recall = r.in_view_samples > 0 ? static_cast<double>(r.in_view_matched) / r.in_view_samples : 0.0;
  r.false_dynamic = a.false_dynamic + b.false_dynamic;
  return r;
}
}  // namespace

TrackEvalReport evaluateTracking(const EpisodeRunner& runner, const TrackEvalOptions& options) {
  TrackEvalReport report;
  const SuiteSpec& suite = runner.suite();
  std::vector<std::string> envs = options.envs;
  if (envs.empty())
    for (const auto& e : suite.environments) envs.push_back(e.name);
  for (const auto& name : envs) {
    const EnvironmentSpec& env = suite.environment(name);
    TrackEvalResult per_env;
    for (int run = 0; run < options.runs; ++run) {
      for (int goal = 1; goal <= env.numTrajectories(); ++goal) {
        TrackEvaluator episode;
        EpisodeOptions eo;
        eo.on_perception = [&](const PerceptionInput& in, const Perception& p) {
          episode.addFrame(p.dynamicObstacles(), in.true_moving_obstacles,
                           obstaclesInView(*in.frame, in.true_moving_obstacles, options.visible_range_m));
        };
        runner.run(name, options.method, run, goal, eo);
        per_env = pool(per_env, episode.result());
        ++report.episodes;
      }
    }
    report.per_env.emplace_back(name, per_env);
    report.total = pool(report.total, per_env);
  }
  return report;
}

}  // namespace vigo
