#include "viz/episode_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

namespace vigo {

namespace {

// Sub-pixel drawing: OpenCV takes fixed-point coordinates with this many fractional bits.
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;
cv::Point fixedPoint(const cv::Point2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x * kScale)),
                   static_cast<int>(std::lround(p.y * kScale)));
}

const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kOutside(242, 242, 242);
const cv::Scalar kGridMinor(236, 236, 236);
const cv::Scalar kGridMajor(214, 214, 214);
const cv::Scalar kObstacleFill(150, 150, 150);
const cv::Scalar kObstacleEdge(95, 95, 95);
const cv::Scalar kText(30, 30, 30);
const cv::Scalar kGoal(140, 70, 20);
const cv::Scalar kStart(200, 90, 0);
const cv::Scalar kCollision(0, 0, 220);
const cv::Scalar kFreeze(0, 140, 255);
const cv::Scalar kSuccess(40, 170, 40);

// Moving obstacles, told apart by colour (BGR).
const std::array<cv::Scalar, 6> kMoverPalette{cv::Scalar(180, 60, 160), cv::Scalar(60, 140, 220),
                                              cv::Scalar(160, 120, 40), cv::Scalar(70, 70, 200),
                                              cv::Scalar(40, 160, 160), cv::Scalar(140, 90, 200)};

const std::vector<cv::Vec3b>& speedLut() {
  static const std::vector<cv::Vec3b> lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
    cv::Mat colours;
    cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
    std::vector<cv::Vec3b> v(256);
    for (int i = 0; i < 256; ++i) v[i] = colours.at<cv::Vec3b>(0, i);
    return v;
  }();
  return lut;
}

cv::Scalar scalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v + 0.0;  // + 0.0: no "-0"
  return s.str();
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour,
          int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

// Outcome markers: red X (collision), orange square (freeze), green circle (success).
void drawOutcomeMarker(cv::Mat& img, const cv::Point2d& p, Outcome o, double r) {
  switch (o) {
    case Outcome::Collision:
      cv::line(img, fixedPoint(p + cv::Point2d(-r, -r)), fixedPoint(p + cv::Point2d(r, r)),
               kCollision, 3, cv::LINE_AA, kShift);
      cv::line(img, fixedPoint(p + cv::Point2d(-r, r)), fixedPoint(p + cv::Point2d(r, -r)),
               kCollision, 3, cv::LINE_AA, kShift);
      break;
    case Outcome::Freeze:
      cv::rectangle(img, fixedPoint(p + cv::Point2d(-r, -r)), fixedPoint(p + cv::Point2d(r, r)),
                    kFreeze, 3, cv::LINE_AA, kShift);
      break;
    case Outcome::Success:
      cv::circle(img, fixedPoint(p), static_cast<int>(std::lround(r * kScale)), kSuccess, 3,
                 cv::LINE_AA, kShift);
      break;
  }
}

double traceTopSpeed(const EpisodeTrace& trace) {
  double v = 0.0;
  for (const auto& s : trace.samples) v = std::max(v, s.velocity.norm());
  return v;
}

}  // namespace

cv::Vec3b speedColour(double speed_mps, double vmax_mps) {
  const double f = vmax_mps > 0 ? std::clamp(speed_mps / vmax_mps, 0.0, 1.0) : 0.0;
  return speedLut()[static_cast<std::size_t>(std::lround(f * 255.0))];
}

EpisodeMapRenderer::EpisodeMapRenderer(const EnvironmentSpec& env, MapStyle style)
    : env_(env), style_(style) {
  if (!(style_.pixels_per_metre > 0)) style_.pixels_per_metre = 40.0;
  const Vec3 e = env_.bounds_max - env_.bounds_min;
  const int w =
      static_cast<int>(std::ceil((e.x() + 2 * style_.margin_m) * style_.pixels_per_metre));
  const int h =
      static_cast<int>(std::ceil((e.y() + 2 * style_.margin_m) * style_.pixels_per_metre));
  plot_ = cv::Rect(0, kCaptionHeightPx, std::max(w, 1), std::max(h, 1));
  // The colour bar and its labels need some height of their own.
  size_ = cv::Size(plot_.width + kColourBarWidthPx, kCaptionHeightPx + std::max(plot_.height, 260));
}

cv::Point2d EpisodeMapRenderer::toPixel(double x, double y) const {
  const double ppm = style_.pixels_per_metre;
  return cv::Point2d(plot_.x + (x - (env_.bounds_min.x() - style_.margin_m)) * ppm,
                     plot_.y + ((env_.bounds_max.y() + style_.margin_m) - y) * ppm);
}

cv::Mat EpisodeMapRenderer::render(const std::vector<MovingObstacle>& movers,
                                   const EpisodeTrace& trace, const EpisodeResult& result) const {
  const double ppm = style_.pixels_per_metre;
  cv::Mat img(size_, CV_8UC3, kOutside);
  auto px = [&](const Vec3& p) { return toPixel(p.x(), p.y()); };

  // The environment: its bounds on white, a 1 m grid (5 m darker).
  const cv::Point2d b0 = toPixel(env_.bounds_min.x(), env_.bounds_max.y());
  const cv::Point2d b1 = toPixel(env_.bounds_max.x(), env_.bounds_min.y());
  cv::rectangle(img, fixedPoint(b0), fixedPoint(b1), kBackground, cv::FILLED, cv::LINE_8, kShift);
  for (int pass = 0; pass < 2; ++pass) {
    for (double x = std::ceil(env_.bounds_min.x()); x <= env_.bounds_max.x(); x += 1.0) {
      const bool major = std::fmod(std::fabs(x), 5.0) < 1e-9;
      if (major != (pass == 1)) continue;
      cv::line(img, fixedPoint(toPixel(x, env_.bounds_min.y())),
               fixedPoint(toPixel(x, env_.bounds_max.y())), major ? kGridMajor : kGridMinor, 1,
               cv::LINE_8, kShift);
    }
    for (double y = std::ceil(env_.bounds_min.y()); y <= env_.bounds_max.y(); y += 1.0) {
      const bool major = std::fmod(std::fabs(y), 5.0) < 1e-9;
      if (major != (pass == 1)) continue;
      cv::line(img, fixedPoint(toPixel(env_.bounds_min.x(), y)),
               fixedPoint(toPixel(env_.bounds_max.x(), y)), major ? kGridMajor : kGridMinor, 1,
               cv::LINE_8, kShift);
    }
  }
  cv::rectangle(img, fixedPoint(b0), fixedPoint(b1), kGridMajor, 1, cv::LINE_8, kShift);
  // Axis labels every 5 m along the bottom and left edges.
  for (double x = std::ceil(env_.bounds_min.x() / 5.0) * 5.0; x <= env_.bounds_max.x(); x += 5.0)
    text(img, fixed(x, 0),
         cv::Point(static_cast<int>(toPixel(x, 0).x) + 2, static_cast<int>(b1.y) - 3), 0.35,
         kGridMajor * 0.6);
  for (double y = std::ceil(env_.bounds_min.y() / 5.0) * 5.0; y <= env_.bounds_max.y(); y += 5.0)
    text(img, fixed(y, 0),
         cv::Point(static_cast<int>(b0.x) + 3, static_cast<int>(toPixel(0, y).y) - 3), 0.35,
         kGridMajor * 0.6);

  // Static obstacles: rotated boxes and vertical cylinders, filled grey.
  for (const auto& s : env_.shapes) {
    if (s.kind == StaticShape::Kind::Cylinder) {
      const int r = static_cast<int>(std::lround(s.radius() * ppm * kScale));
      cv::circle(img, fixedPoint(px(s.center)), r, kObstacleFill, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(img, fixedPoint(px(s.center)), r, kObstacleEdge, 1, cv::LINE_AA, kShift);
    } else {
      const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
      const double hx = 0.5 * s.size.x(), hy = 0.5 * s.size.y();
      std::vector<cv::Point> corners;
      for (const auto& [ax, ay] : {std::pair{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}})
        corners.push_back(
            fixedPoint(toPixel(s.center.x() + c * ax - sn * ay, s.center.y() + sn * ax + c * ay)));
      cv::fillConvexPoly(img, corners, kObstacleFill, cv::LINE_AA, kShift);
      cv::polylines(img, corners, true, kObstacleEdge, 1, cv::LINE_AA, kShift);
    }
  }

  // Moving obstacles: their paths over the episode (thin lines) and where they were at its end.
  const double t_end = trace.samples.empty()
                           ? result.flight_time_s
                           : std::max(trace.samples.back().t, result.flight_time_s);
  const double step = style_.mover_path_step_s > 0 ? style_.mover_path_step_s : 0.05;
  const int n_steps = std::min(200000, static_cast<int>(std::ceil(t_end / step)));
  for (std::size_t i = 0; i < movers.size(); ++i) {
    const MovingObstacle& mo = movers[i];
    const cv::Scalar colour = kMoverPalette[i % kMoverPalette.size()];
    std::vector<cv::Point> path;
    for (int k = 0; k <= n_steps; ++k)
      path.push_back(fixedPoint(px(mo.trajectory.position(std::min(k * step, t_end)))));
    cv::polylines(img, path, false, colour, 1, cv::LINE_AA, kShift);
    cv::circle(img, path.front(), 3 * static_cast<int>(kScale), colour, cv::FILLED, cv::LINE_AA,
               kShift);
    const Vec3 end = mo.trajectory.position(t_end);
    const cv::Point2d e0 = toPixel(end.x() - 0.5 * mo.size.x(), end.y() + 0.5 * mo.size.y());
    const cv::Point2d e1 = toPixel(end.x() + 0.5 * mo.size.x(), end.y() - 0.5 * mo.size.y());
    cv::Mat overlay = img.clone();
    cv::rectangle(overlay, fixedPoint(e0), fixedPoint(e1), colour, cv::FILLED, cv::LINE_AA, kShift);
    cv::addWeighted(overlay, 0.45, img, 0.55, 0.0, img);
    cv::rectangle(img, fixedPoint(e0), fixedPoint(e1), colour, 2, cv::LINE_AA, kShift);
    text(img, mo.name, cv::Point(static_cast<int>(e1.x) + 3, static_cast<int>(e0.y) + 4), 0.38,
         colour);
  }

  // The goals of the environment, numbered; this episode's start and goal stand out.
  for (std::size_t i = 0; i < env_.goals.size(); ++i) {
    const cv::Point2d g = px(env_.goals[i]);
    cv::circle(img, fixedPoint(g), 5 * static_cast<int>(kScale), kGoal, 1, cv::LINE_AA, kShift);
    text(img, std::to_string(i), cv::Point(static_cast<int>(g.x) + 7, static_cast<int>(g.y) - 6),
         0.45, kGoal);
  }
  const cv::Point2d start = px(trace.start), goal = px(trace.goal);
  cv::circle(img, fixedPoint(start), 7 * static_cast<int>(kScale), kStart, cv::FILLED, cv::LINE_AA,
             kShift);
  cv::circle(img, fixedPoint(goal), 10 * static_cast<int>(kScale), kStart, 2, cv::LINE_AA, kShift);
  cv::circle(img, fixedPoint(goal), 4 * static_cast<int>(kScale), kStart, cv::FILLED, cv::LINE_AA,
             kShift);
  text(img, "start", cv::Point(static_cast<int>(start.x) - 18, static_cast<int>(start.y) + 20), 0.4,
       kStart);
  text(img, "goal", cv::Point(static_cast<int>(goal.x) + 13, static_cast<int>(goal.y) + 14), 0.4,
       kStart);

  // The flown trajectory, coloured by speed.
  double vmax = style_.speed_max_mps > 0
                    ? style_.speed_max_mps
                    : std::max(0.5, std::ceil(traceTopSpeed(trace) / 0.5) * 0.5);
  for (std::size_t i = 1; i < trace.samples.size(); ++i) {
    const TraceSample& a = trace.samples[i - 1];
    const TraceSample& b = trace.samples[i];
    const double v = 0.5 * (a.velocity.norm() + b.velocity.norm());
    cv::line(img, fixedPoint(px(a.position)), fixedPoint(px(b.position)),
             scalar(speedColour(v, vmax)), std::max(1, style_.trajectory_thickness_px), cv::LINE_AA,
             kShift);
  }

  // Where the outcome happened.
  const Vec3 last = trace.samples.empty() ? trace.start : trace.samples.back().position;
  drawOutcomeMarker(img, px(last), result.outcome, 9.0);

  // Colour bar (speed) and the marker legend, right of the map.
  const int bx = plot_.x + plot_.width + 14, by = plot_.y + 44, bh = 150, bw = 16;
  text(img, "speed", cv::Point(bx - 4, by - 24), 0.4, kText);
  text(img, "(m/s)", cv::Point(bx - 4, by - 9), 0.35, kText);
  for (int row = 0; row < bh; ++row) {
    const double v = vmax * (1.0 - static_cast<double>(row) / (bh - 1));
    cv::line(img, cv::Point(bx, by + row), cv::Point(bx + bw - 1, by + row),
             scalar(speedColour(v, vmax)));
  }
  cv::rectangle(img, cv::Point(bx - 1, by - 1), cv::Point(bx + bw, by + bh), kText, 1);
  for (int k = 0; k <= 2; ++k) {
    const int row = by + (bh - 1) * (2 - k) / 2;
    cv::line(img, cv::Point(bx + bw, row), cv::Point(bx + bw + 3, row), kText);
    text(img, fixed(vmax * k / 2.0, 2), cv::Point(bx + bw + 6, row + 4), 0.35, kText);
  }
  int ly = by + bh + 24;
  for (Outcome o : {Outcome::Collision, Outcome::Freeze, Outcome::Success}) {
    drawOutcomeMarker(img, cv::Point2d(bx + 6, ly), o, 5.0);
    text(img, outcomeName(o), cv::Point(bx + 18, ly + 4), 0.35, kText);
    ly += 22;
  }

  // One-line caption: env, method, run, goal, outcome, reason (shrunk to fit).
  const std::string caption =
      result.key.env + " | " + result.key.method + " | run " + std::to_string(result.key.run) +
      " | goal " + std::to_string(result.key.goal) + " | " + outcomeName(result.outcome) + " | " +
      result.reason + " | " + fixed(result.flight_time_s, 2) + " s";
  cv::rectangle(img, cv::Point(0, 0), cv::Point(size_.width - 1, kCaptionHeightPx - 1),
                cv::Scalar(250, 250, 250), cv::FILLED);
  double scale = 0.5;
  int baseline = 0;
  const int room = size_.width - 12;
  const int width = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  if (width > room) scale = std::max(0.25, scale * room / width);
  text(img, caption, cv::Point(6, kCaptionHeightPx - 8), scale, kText);
  return img;
}

std::vector<unsigned char> encodePng(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, 6, cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  if (!cv::imencode(".png", image, bytes, params)) throw std::runtime_error("PNG encoding failed");
  return bytes;
}

void writeEpisodeMap(const EnvironmentSpec& env, const std::vector<MovingObstacle>& movers,
                     const EpisodeTrace& trace, const EpisodeResult& result,
                     const std::string& png_path, const MapStyle& style) {
  const cv::Mat img = EpisodeMapRenderer(env, style).render(movers, trace, result);
  std::vector<unsigned char> bytes;
  try {
    bytes = encodePng(img);
  } catch (const std::exception& e) {
    throw PictureError(png_path, e.what());
  }
  std::ofstream out(png_path, std::ios::binary | std::ios::trunc);
  if (!out) throw PictureError(png_path, "cannot open for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw PictureError(png_path, "cannot write");
}

}  // namespace vigo
