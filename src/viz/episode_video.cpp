#include "viz/episode_video.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "viz/chase_camera.h"

namespace vigo {

namespace {

const cv::Scalar kTrajectory(255, 220, 0);  // cyan
const cv::Scalar kTrack(220, 60, 220);      // magenta
const cv::Scalar kCone(0, 215, 255);        // yellow
const cv::Scalar kGuide(60, 60, 255);       // red
const cv::Scalar kProposal(255, 255, 255);  // white
const cv::Scalar kFused(60, 230, 60);       // green
const cv::Scalar kTrueMover(0, 140, 255);   // orange
const cv::Scalar kDrone(40, 40, 230);

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

// Text with a dark outline, legible on any background.
void label(cv::Mat& img, const std::string& s, cv::Point at, double scale,
           const cv::Scalar& colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// What the overlays show, gathered once per frame.
struct Overlay {
  std::vector<DynamicObstacle> tracks;
  std::vector<Vec3> trajectory;
  std::vector<PlannerDiagnostics::Guide> guides;
  double horizon_s{2.0};
  double margin_m{0.0};
  std::optional<double> end_margin_m;  // PlannerDiagnostics::Cone::end_margin_m
  double plan_z{1.0};
};

// The predicted region of an obstacle (paper Sec. III-D) as a closed outline at height z: the
// hull of the circle around its current position and the end circle at position + horizon *
// velocity (of radius 0 for the paper's cone, the full radius for the tube, the obstacle radius
// plus end_margin_m for the frustum).
std::vector<Vec3> coneOutline(const DynamicObstacle& o, double horizon_s, double margin_m,
                              const std::optional<double>& end_margin_m, double z) {
  const double half_diag = 0.5 * std::hypot(o.size.x(), o.size.y());
  const double r = half_diag + margin_m;
  const double r_end = end_margin_m ? std::min(r, half_diag + *end_margin_m) : 0.0;
  const Vec2 c = o.position.head<2>();
  const Vec2 apex = c + horizon_s * o.velocity.head<2>();
  const Vec2 d = apex - c;
  const double dist = d.norm();
  constexpr int kSegments = 48;
  std::vector<Vec3> out;
  if (dist + r_end <= r + 1e-6) {
    for (int k = 0; k <= kSegments; ++k) {
      const double a = 2 * M_PI * k / kSegments;
      out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z);
    }
    return out;
  }
  // The tangent points sit at +-acos((r - r_end) / dist) from the direction to the end circle;
  // the outline runs along the far arc of the start circle, then the near arc of the end one.
  const double base = std::atan2(d.y(), d.x());
  const double half = std::acos((r - r_end) / dist);
  for (int k = 0; k <= kSegments; ++k) {
    const double a = base + half + (2 * M_PI - 2 * half) * k / kSegments;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z);
  }
  const int end_segments = r_end > 0.0 ? kSegments / 2 : 0;
  for (int k = 0; k <= end_segments; ++k) {
    const double a = base - half + (end_segments > 0 ? 2 * half * k / end_segments : 0.0);
    out.emplace_back(apex.x() + r_end * std::cos(a), apex.y() + r_end * std::sin(a), z);
  }
  out.push_back(out.front());
  return out;
}

std::array<Vec3, 8> boxCorners(const Vec3& center, const Vec3& size) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    c[i] = center + 0.5 * Vec3((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(),
                               (i & 4) ? size.z() : -size.z());
  return c;
}
constexpr std::array<std::pair<int, int>, 12> kBoxEdges{{{0, 1},
                                                         {2, 3},
                                                         {4, 5},
                                                         {6, 7},
                                                         {0, 2},
                                                         {1, 3},
                                                         {4, 6},
                                                         {5, 7},
                                                         {0, 4},
                                                         {1, 5},
                                                         {2, 6},
                                                         {3, 7}}};

// A world polyline in the chase view; pieces behind the camera are left out.
void drawPolyline3d(cv::Mat& img, const ChaseCamera& cam, const std::vector<Vec3>& pts,
                    const cv::Scalar& colour, int thickness) {
  std::optional<cv::Point2d> prev;
  for (const Vec3& p : pts) {
    const std::optional<cv::Point2d> q = cam.project(p);
    if (prev && q) cv::line(img, *prev, *q, colour, thickness, cv::LINE_AA);
    prev = q;
  }
}

// Pixel of a world point in a depth frame, if in front of the camera.
std::optional<cv::Point2d> projectDepth(const DepthFrame& f, const Vec3& world) {
  const Vec3 c = f.world_T_camera.inverse() * world;
  if (c.z() <= 0.05) return std::nullopt;
  const CameraIntrinsics& k = f.intrinsics;
  return cv::Point2d(k.cx + k.fx * c.x() / c.z(), k.cy + k.fy * c.y() / c.z());
}

// The image rectangle around a projected world box (nullopt if any corner is behind).
std::optional<cv::Rect2d> projectBox(const DepthFrame& f, const Box3& b) {
  double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
  for (const Vec3& p : boxCorners(b.center, b.size)) {
    const auto q = projectDepth(f, p);
    if (!q) return std::nullopt;
    u0 = std::min(u0, q->x), v0 = std::min(v0, q->y), u1 = std::max(u1, q->x),
    v1 = std::max(v1, q->y);
  }
  return cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
}

// Top-down inset centred on the drone: static shapes, true movers, tracks and cones,
// trajectory, guide points.
cv::Mat topDownInset(const World& world, const VehicleState& s, const Overlay& ov,
                     const VideoStyle& style) {
  const int n = std::max(40, style.inset_size_px);
  const double ppm = n / std::max(1.0, style.inset_span_m);
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(45, 40, 35));
  auto px = [&](double x, double y) {
    return cv::Point2d(0.5 * n + (x - s.position.x()) * ppm, 0.5 * n - (y - s.position.y()) * ppm);
  };
  auto pxv = [&](const Vec3& p) { return px(p.x(), p.y()); };
  for (const auto& sh : world.environment().shapes) {
    if (sh.kind == StaticShape::Kind::Cylinder) {
      cv::circle(img, pxv(sh.center), std::max(1, static_cast<int>(std::lround(sh.radius() * ppm))),
                 cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
    } else {
      const double c = std::cos(sh.yaw), sn = std::sin(sh.yaw), hx = 0.5 * sh.size.x(),
                   hy = 0.5 * sh.size.y();
      std::vector<cv::Point> corners;
      for (const auto& [ax, ay] : {std::pair{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
        corners.push_back(px(sh.center.x() + c * ax - sn * ay, sh.center.y() + sn * ax + c * ay));
      cv::fillConvexPoly(img, corners, cv::Scalar(150, 150, 150), cv::LINE_AA);
    }
  }
  for (const auto& o : world.movingObstaclesAt(world.time()))
    cv::rectangle(img, px(o.position.x() - 0.5 * o.size.x(), o.position.y() + 0.5 * o.size.y()),
                  px(o.position.x() + 0.5 * o.size.x(), o.position.y() - 0.5 * o.size.y()),
                  kTrueMover, 1, cv::LINE_AA);
  for (const auto& o : ov.tracks) {
    std::vector<cv::Point> cone;
    for (const Vec3& p : coneOutline(o, ov.horizon_s, ov.margin_m, ov.end_margin_m, 0.0))
      cone.push_back(pxv(p));
    cv::polylines(img, cone, false, kCone, 1, cv::LINE_AA);
    cv::rectangle(img, px(o.position.x() - 0.5 * o.size.x(), o.position.y() + 0.5 * o.size.y()),
                  px(o.position.x() + 0.5 * o.size.x(), o.position.y() - 0.5 * o.size.y()), kTrack,
                  2, cv::LINE_AA);
  }
  for (std::size_t i = 1; i < ov.trajectory.size(); ++i)
    cv::line(img, pxv(ov.trajectory[i - 1]), pxv(ov.trajectory[i]), kTrajectory, 2, cv::LINE_AA);
  for (const auto& g : ov.guides) cv::circle(img, pxv(g.point), 2, kGuide, cv::FILLED, cv::LINE_AA);
  const double yaw = s.yaw();
  cv::circle(img, pxv(s.position), 4, kDrone, cv::FILLED, cv::LINE_AA);
  cv::line(img, pxv(s.position), pxv(s.position + 0.6 * Vec3(std::cos(yaw), std::sin(yaw), 0)),
           kDrone, 2, cv::LINE_AA);
  cv::rectangle(img, cv::Point(0, 0), cv::Point(n - 1, n - 1), cv::Scalar(200, 200, 200), 1);
  return img;
}

}  // namespace

EpisodeVideoWriter::EpisodeVideoWriter(VideoStyle style) : style_(std::move(style)) {}

EpisodeVideoWriter::~EpisodeVideoWriter() { close(); }

void EpisodeVideoWriter::open(const std::string& path, int width, int height) {
  close();
  if (width < 4 || height < 4 || width % 2 != 0 || height % 2 != 0)
    throw PictureError(path, "video size must be even and at least 4 x 4, got " +
                                 std::to_string(width) + " x " + std::to_string(height));
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw PictureError(path,
                       "cannot write a video: directory " + parent.string() + " does not exist");
  path_ = path;
  size_ = cv::Size(width, height);
  frames_ = 0;
  writer_.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), style_.fps, size_,
               true);
  if (!writer_.isOpened())
    throw PictureError(
        path,
        "cannot open an MP4 video writer (fourcc 'mp4v'): OpenCV's FFmpeg backend or its "
        "MPEG-4 encoder is missing, or the file is not writable");
}

void EpisodeVideoWriter::close() {
  if (writer_.isOpened()) writer_.release();
  chase_.reset();  // its GL objects go while the process's context is still current
  chase_world_ = nullptr;
}

std::function<void(const DepthFrame&, World&, const Perception&, const Planner&)>
EpisodeVideoWriter::onView() {
  return [this](const DepthFrame& f, World& w, const Perception& p, const Planner& pl) {
    addFrame(f, w, p, pl);
  };
}

void EpisodeVideoWriter::addFrame(const DepthFrame& frame, World& world,
                                  const Perception& perception, const Planner& planner) {
  if (!writer_.isOpened()) return;
  if (style_.max_frames > 0 && frames_ >= style_.max_frames) return;
  const cv::Mat img = compose(frame, world, perception, planner);
  writer_.write(img);
  ++frames_;
}

cv::Mat EpisodeVideoWriter::compose(const DepthFrame& frame, World& world,
                                    const Perception& perception, const Planner& planner) {
  const int half = size_.width / 2, h = size_.height;
  // One chase renderer per world (a new episode brings a new model).
  if (!chase_ || chase_world_ != &world || &chase_->world() != &world) {
    chase_.reset();
    ChaseCameraSpec spec;
    spec.width = half;
    spec.height = h;
    spec.distance_m = style_.chase_distance_m;
    spec.elevation_deg = style_.chase_elevation_deg;
    chase_ = std::make_unique<ChaseCamera>(world, spec);
    chase_world_ = &world;
  }
  const VehicleState s = world.vehicleState();

  Overlay ov;
  ov.tracks = perception.dynamicObstacles();
  ov.trajectory = planner.currentTrajectory();
  ov.horizon_s = style_.prediction_horizon_s;
  ov.margin_m = style_.cone_margin_m;
  ov.plan_z = ov.trajectory.empty() ? s.position.z() : ov.trajectory.front().z();
  const PlannerDiagnostics planned = planner.diagnostics();
  ov.guides = planned.guides;
  if (style_.cones_from_planner && planned.cone) {
    ov.horizon_s = planned.cone->horizon_s;
    ov.margin_m = planned.cone->margin_m;
    ov.end_margin_m = planned.cone->end_margin_m;
  }

  cv::Mat out(size_, CV_8UC3, cv::Scalar(0, 0, 0));

  // Left: the chase view with the overlays drawn in the world.
  cv::Mat left = out(cv::Rect(0, 0, half, h));
  cv::Mat chase;
  chase_->render(s.position, s.yaw(), &chase);
  chase.copyTo(left);
  for (const auto& o : ov.tracks) {
    drawPolyline3d(left, *chase_,
                   coneOutline(o, ov.horizon_s, ov.margin_m, ov.end_margin_m, ov.plan_z), kCone, 1);
    const auto c = boxCorners(o.position, o.size);
    for (const auto& [a, b] : kBoxEdges) drawPolyline3d(left, *chase_, {c[a], c[b]}, kTrack, 2);
    if (const auto top = chase_->project(o.position + Vec3(0, 0, 0.5 * o.size.z() + 0.15))) {
      std::ostringstream id;
      id << '#' << o.id << ' ' << fixed(o.velocity.head<2>().norm(), 1) << " m/s";
      label(left, id.str(), *top, 0.4, kTrack);
    }
  }
  drawPolyline3d(left, *chase_, ov.trajectory, kTrajectory, 2);
  for (const auto& g : ov.guides) {
    if (const auto q = chase_->project(g.point))
      cv::circle(left, *q, 3, kGuide, cv::FILLED, cv::LINE_AA);
    drawPolyline3d(left, *chase_, {g.point, g.point + 0.3 * g.direction.normalized()}, kGuide, 1);
  }
  const cv::Mat inset = topDownInset(world, s, ov, style_);
  // Small enough to leave the drone (the middle of the view) in sight.
  const int isz = std::min({inset.cols, static_cast<int>(0.42 * h), static_cast<int>(0.32 * half)});
  if (isz > 20) {
    cv::Mat small;
    cv::resize(inset, small, cv::Size(isz, isz), 0, 0, cv::INTER_AREA);
    small.copyTo(left(cv::Rect(half - isz - 6, 6, isz, isz)));
  }
  if (!style_.title.empty())
    label(left, style_.title, cv::Point(8, 20), 0.5, cv::Scalar(255, 255, 255));
  label(left,
        "t " + fixed(frame.time_s, 2) + " s   v " + fixed(s.velocity.norm(), 2) + " m/s   tracks " +
            std::to_string(ov.tracks.size()) +
            (ov.guides.empty() ? "" : "   guides " + std::to_string(ov.guides.size())),
        cv::Point(8, h - 12), 0.45, cv::Scalar(255, 255, 255));

  // Right: the depth image, near bright, invalid black, with the detections.
  cv::Mat right = out(cv::Rect(half, 0, half, h));
  const int fw = frame.intrinsics.width, fh = frame.intrinsics.height;
  if (fw > 0 && fh > 0 && frame.depth_m.size() == static_cast<std::size_t>(fw) * fh) {
    cv::Mat grey(fh, fw, CV_8UC1), valid(fh, fw, CV_8UC1);
    const double zmax = style_.depth_max_m > 0 ? style_.depth_max_m : 10.0;
    for (int v = 0; v < fh; ++v) {
      for (int u = 0; u < fw; ++u) {
        const float z = frame.at(u, v);
        grey.at<unsigned char>(v, u) =
            static_cast<unsigned char>(std::lround(255.0 * (1.0 - std::clamp(z / zmax, 0.0, 1.0))));
        valid.at<unsigned char>(v, u) = z > 0 ? 255 : 0;
      }
    }
    cv::Mat colour, scaled_valid;
    cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
    colour.setTo(cv::Scalar(0, 0, 0), valid == 0);
    cv::resize(colour, right, right.size(), 0, 0, cv::INTER_NEAREST);
    const double sx = static_cast<double>(half) / fw, sy = static_cast<double>(h) / fh;
    auto rect = [&](double u0, double v0, double u1, double v1, const cv::Scalar& c, int thick) {
      cv::rectangle(right, cv::Point2d(u0 * sx, v0 * sy), cv::Point2d(u1 * sx, v1 * sy), c, thick,
                    cv::LINE_AA);
    };
    const PerceptionDiagnostics seen = perception.diagnostics();
    for (const auto& p : seen.proposals) rect(p.u_min, p.v_min, p.u_max, p.v_max, kProposal, 1);
    for (const Box3& f : seen.fused)
      if (const auto r = projectBox(frame, f))
        rect(r->x, r->y, r->x + r->width, r->y + r->height, kFused, 2);
    for (const auto& o : ov.tracks)
      if (const auto r = projectBox(frame, Box3{o.position, o.size}))
        rect(r->x, r->y, r->x + r->width, r->y + r->height, kTrack, 1);
  }
  label(right, "depth  proposals", cv::Point(8, 20), 0.45, cv::Scalar(255, 255, 255));
  label(right, "fused", cv::Point(150, 20), 0.45, kFused);
  label(right, "tracked", cv::Point(205, 20), 0.45, kTrack);
  label(right, "cone", cv::Point(8, 40), 0.45, kCone);
  label(right, "trajectory", cv::Point(58, 40), 0.45, kTrajectory);
  label(right, "guide pts", cv::Point(160, 40), 0.45, kGuide);
  return out;
}

}  // namespace vigo
