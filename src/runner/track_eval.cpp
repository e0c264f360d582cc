#include "runner/track_eval.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "runner/batch_runner.h"  // EpisodeTask, crashTestHooks
#include "runner/worker_pool.h"

namespace vigo {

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
    r.position_error_m =
        (a.position_error_m * a.matched_samples + b.position_error_m * b.matched_samples) / n;
    r.velocity_error_mps =
        (a.velocity_error_mps * a.matched_samples + b.velocity_error_mps * b.matched_samples) / n;
    r.size_error_m = (a.size_error_m * a.matched_samples + b.size_error_m * b.matched_samples) / n;
  }
  r.recall =
      r.in_view_samples > 0 ? static_cast<double>(r.in_view_matched) / r.in_view_samples : 0.0;
  r.false_dynamic = a.false_dynamic + b.false_dynamic;
  return r;
}

// Diagnostics for --samples, one CSV line per
//   matched confirmed track (its true obstacle from the evaluator's own matching):
//     M,env,run,goal,time,track id,track age,truth index,truth distance to camera,truth x,y,
//     truth vx,vy,track x,y,z,track vx,vy,track size x,y,z,camera x,y,measured box x,y,
//     measured box size x,y
//   confirmed track that matched nothing (a false dynamic sample):
//     F,env,run,goal,time,track id,track age,track x,y,track size x,y,z
//   true obstacle in view (is it confirmed, and how near are the nearest track, fused box and
//   proposal of the vision pipeline; -1 and 1e9 without one):
//     V,env,run,goal,time,truth index,distance to camera,matched,nearest track distance,its age,
//     its votes,its dynamic flag,nearest fused box distance,its size x,y,z,nearest proposal
//     distance,true speed
//   track detected in this frame, confirmed or not (its whole measured history, for replaying
//   estimators offline):
//     T,env,run,goal,time,track id,track age,dynamic flag,measured box x,y,size x,y,z,
//     nearest true obstacle index (-1 if none within 1 m),its x,y,vx,vy,camera x,y,cut by the
//     image's side (0/1)
void writeSamples(std::ostream& os, const std::string& env, int run, int goal,
                  const PerceptionInput& in, const Perception& p,
                  const std::vector<DynamicObstacle>& confirmed, const std::vector<int>& match,
                  const std::vector<bool>& in_view) {
  const auto& truth = in.true_moving_obstacles;
  const Vec3 cam = in.frame->world_T_camera.translation();
  const double t = in.frame->time_s;
  const PerceptionDiagnostics seen = p.diagnostics();
  std::vector<bool> matched(truth.size(), false);
  for (std::size_t k = 0; k < confirmed.size(); ++k) {
    const DynamicObstacle& c = confirmed[k];
    const int best = match[k];
    int age = -1;
    Box3 meas;
    for (const PerceptionDiagnostics::Track& tr : seen.tracks)
      if (tr.id == c.id) {
        age = tr.age;
        if (tr.last_measured) meas = *tr.last_measured;
      }
    if (best < 0) {
      os << "F," << env << ',' << run << ',' << goal << ',' << t << ',' << c.id << ',' << age << ','
         << c.position.x() << ',' << c.position.y() << ',' << c.size.x() << ',' << c.size.y() << ','
         << c.size.z() << "\n";
      continue;
    }
    matched[best] = true;
    const DynamicObstacle& o = truth[best];
    os << "M," << env << ',' << run << ',' << goal << ',' << t << ',' << c.id << ',' << age << ','
       << best << ',' << (o.position - cam).head<2>().norm() << ',' << o.position.x() << ','
       << o.position.y() << ',' << o.velocity.x() << ',' << o.velocity.y() << ',' << c.position.x()
       << ',' << c.position.y() << ',' << c.position.z() << ',' << c.velocity.x() << ','
       << c.velocity.y() << ',' << c.size.x() << ',' << c.size.y() << ',' << c.size.z() << ','
       << cam.x() << ',' << cam.y() << ',' << meas.center.x() << ',' << meas.center.y() << ','
       << meas.size.x() << ',' << meas.size.y() << "\n";
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!in_view[i]) continue;
    const Vec2 q = truth[i].position.head<2>();
    double dt_near = 1e9, df = 1e9, dp = 1e9;
    int votes = -1, age = -1, dyn = 0;
    Vec3 fsize = Vec3::Zero();
    for (const PerceptionDiagnostics::Track& tr : seen.tracks) {
      const double d = (tr.box.center.head<2>() - q).norm();
      if (d < dt_near) {
        dt_near = d;
        age = tr.age;
        votes = tr.votes;
        dyn = tr.dynamic ? 1 : 0;
      }
    }
    for (const Box3& f : seen.fused) {
      const double d = (f.center.head<2>() - q).norm();
      if (d < df) df = d, fsize = f.size;
    }
    for (const PerceptionDiagnostics::Proposal& r : seen.proposals)
      dp = std::min(dp, (r.world_box.center.head<2>() - q).norm());
    os << "V," << env << ',' << run << ',' << goal << ',' << t << ',' << i << ','
       << (truth[i].position - cam).head<2>().norm() << ',' << (matched[i] ? 1 : 0) << ','
       << dt_near << ',' << age << ',' << votes << ',' << dyn << ',' << df << ',' << fsize.x()
       << ',' << fsize.y() << ',' << fsize.z() << ',' << dp << ','
       << truth[i].velocity.head<2>().norm() << "\n";
  }
  for (const PerceptionDiagnostics::Track& tr : seen.tracks) {
    if (tr.missed > 0 || !tr.last_measured) continue;
    const Box3& m = *tr.last_measured;
    int near = -1;
    double near_d = 1.0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double d = (truth[i].position - m.center).head<2>().norm();
      if (d < near_d) near_d = d, near = static_cast<int>(i);
    }
    const Vec3 tp = near >= 0 ? truth[near].position : Vec3::Zero();
    const Vec3 tv = near >= 0 ? truth[near].velocity : Vec3::Zero();
    os << "T," << env << ',' << run << ',' << goal << ',' << t << ',' << tr.id << ',' << tr.age
       << ',' << (tr.dynamic ? 1 : 0) << ',' << m.center.x() << ',' << m.center.y() << ','
       << m.size.x() << ',' << m.size.y() << ',' << m.size.z() << ',' << near << ',' << tp.x()
       << ',' << tp.y() << ',' << tv.x() << ',' << tv.y() << ',' << cam.x() << ',' << cam.y() << ','
       << (tr.cut_by_view ? 1 : 0) << "\n";
  }
}

}  // namespace

namespace {

// Lossless text form of an episode's evaluation (doubles in hexadecimal), one line.
std::string serializeTrackEval(const TrackEvalResult& r) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%a %a %a %a %d %ld %ld %ld\n", r.position_error_m,
                r.velocity_error_mps, r.size_error_m, r.recall, r.false_dynamic, r.matched_samples,
                r.in_view_samples, r.in_view_matched);
  return buf;
}

// Reads serializeTrackEval's line from the start of `text`; returns the position after it.
std::size_t deserializeTrackEval(const std::string& text, TrackEvalResult* r) {
  const std::size_t end = text.find('\n');
  const std::string line = text.substr(0, end);
  if (end == std::string::npos ||
      std::sscanf(line.c_str(), "%la %la %la %la %d %ld %ld %ld", &r->position_error_m,
                  &r->velocity_error_mps, &r->size_error_m, &r->recall, &r->false_dynamic,
                  &r->matched_samples, &r->in_view_samples, &r->in_view_matched) != 8)
    throw std::runtime_error("track-eval: malformed episode result '" + line + "'");
  return end + 1;
}

}  // namespace

TrackEvalReport evaluateTracking(const EpisodeRunner& runner, const TrackEvalOptions& options) {
  const SuiteSpec& suite = runner.suite();
  std::vector<std::string> envs = options.envs;
  if (envs.empty())
    for (const auto& e : suite.environments) envs.push_back(e.name);
  runner.method(options.method);   // a bad method is bad input here, before any worker starts
  std::vector<EpisodeTask> tasks;  // in the order their evaluations are pooled
  for (const auto& name : envs) {
    const EnvironmentSpec& env = suite.environment(name);
    for (int run = options.first_run; run < options.first_run + options.runs; ++run)
      for (int goal = 1; goal <= env.numTrajectories(); ++goal)
        tasks.push_back(EpisodeTask{options.method, name, run, goal});
  }

  // One episode (in a worker): its evaluation, then its --samples lines, formatted as the
  // samples stream is.
  auto work = [&](long i) {
    const EpisodeTask& t = tasks[i];
    crashTestHooks(t);
    std::ostringstream samples;
    if (options.samples != nullptr) samples.copyfmt(*options.samples);
    TrackEvaluator episode;
    EpisodeOptions eo;
    eo.on_perception = [&](const PerceptionInput& in, const Perception& p) {
      const std::vector<DynamicObstacle> confirmed = p.dynamicObstacles();
      // In view of any camera (a method's rig has more than the forward one).
      std::vector<bool> in_view =
          obstaclesInView(*in.frame, in.true_moving_obstacles, options.visible_range_m);
      for (const DepthFrame* f : in.rig_frames) {
        const std::vector<bool> v =
            obstaclesInView(*f, in.true_moving_obstacles, options.visible_range_m);
        for (std::size_t i = 0; i < in_view.size(); ++i) in_view[i] = in_view[i] || v[i];
      }
      const std::vector<int> match = episode.addFrame(confirmed, in.true_moving_obstacles, in_view);
      if (options.samples != nullptr)
        writeSamples(samples, t.env, t.run, t.goal, in, p, confirmed, match, in_view);
    };
    runner.run(t.env, t.method, t.run, t.goal, eo);
    return serializeTrackEval(episode.result()) + samples.str();
  };

  // In the parent, in episode order: the samples written, then the evaluations pooled exactly
  // as one process flying the episodes one after another pooled them.
  std::vector<TrackEvalResult> results(tasks.size());
  WorkerPoolOptions workers;
  workers.jobs = options.jobs;
  runInWorkersInOrder(
      tasks.size(), work,
      [&](long i, std::string&& payload) {
        const std::size_t samples_at = deserializeTrackEval(payload, &results[i]);
        if (options.samples != nullptr)
          options.samples->write(payload.data() + samples_at,
                                 static_cast<std::streamsize>(payload.size() - samples_at));
      },
      [&](long i) {
        const EpisodeTask& t = tasks[i];
        return "episode " + t.env + " run " + std::to_string(t.run) + " goal " +
               std::to_string(t.goal) + " (method " + t.method + ")";
      },
      workers);
  TrackEvalReport report;
  std::size_t i = 0;
  for (const auto& name : envs) {
    const EnvironmentSpec& env = suite.environment(name);
    TrackEvalResult per_env;
    for (int run = 0; run < options.runs; ++run) {
      for (int goal = 1; goal <= env.numTrajectories(); ++goal) {
        per_env = pool(per_env, results[i++]);
        ++report.episodes;
      }
    }
    report.per_env.emplace_back(name, per_env);
    report.total = pool(report.total, per_env);
  }
  return report;
}

}  // namespace vigo
