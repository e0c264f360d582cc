// Pictures of one episode, second the video: one MP4 frame per depth frame. Left, a chase view
// of the drone (MuJoCo, off-screen RGB) with the tracked obstacles, their predicted cones, the
// current trajectory and the guide points drawn in, and a top-down inset of the same; right,
// the depth image (colour-mapped, invalid black) with the u-depth proposals and fused boxes.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "core/depth_image.h"
#include "perception/perception.h"
#include "planning/planner.h"
#include "sim/world.h"
#include "viz/episode_map.h"

namespace vigo {

class ChaseCamera;

struct VideoStyle {
  double fps{30.0};                  // the depth camera's rate: one video frame per depth frame
  std::string title;                 // drawn on every frame, e.g. "course | vigo | run 0 | goal 2"
  double prediction_horizon_s{2.0};  // apex of a cone = position + velocity * horizon
  double cone_margin_m{0.0};  // added to the obstacle's half-diagonal (ViGO: its safety distance)
  bool cones_from_planner{true};  // take horizon and margin from a VigoPlanner's configuration
  double depth_max_m{10.0};       // top of the depth colour scale
  double inset_span_m{12.0};      // the top-down inset shows this many metres across
  int inset_size_px{200};
  int max_frames{0};  // stop writing after this many frames; 0 = no limit
  double chase_distance_m{4.5};
  double chase_elevation_deg{-28.0};
};

class EpisodeVideoWriter {
 public:
  explicit EpisodeVideoWriter(VideoStyle style = {});
  ~EpisodeVideoWriter();  // closes the file
  EpisodeVideoWriter(const EpisodeVideoWriter&) = delete;
  EpisodeVideoWriter& operator=(const EpisodeVideoWriter&) = delete;

  // Start an MP4 (fourcc mp4v) of width x height pixels at style.fps: the chase view fills the
  // left half, the depth view the right half (each (width / 2) x height; width even). Throws
  // PictureError naming the file when no writer opens (no MPEG-4 encoder, unwritable path).
  void open(const std::string& path, int width = 1280, int height = 480);
  // One frame; the signature of EpisodeOptions::on_view. Does nothing when not open or after
  // style.max_frames frames.
  void addFrame(const DepthFrame& frame, World& world, const Perception& perception,
                const Planner& planner);
  // Finish the file (also done by the destructor). Frees the chase renderer.
  void close();

  bool isOpen() const { return writer_.isOpened(); }
  int framesWritten() const { return frames_; }
  // A callback for EpisodeOptions::on_view that writes into this writer (which must outlive it).
  std::function<void(const DepthFrame&, World&, const Perception&, const Planner&)> onView();
  // The picture addFrame writes, without writing it (BGR, width x height).
  cv::Mat compose(const DepthFrame& frame, World& world, const Perception& perception,
                  const Planner& planner);

 private:
  VideoStyle style_;
  std::string path_;
  cv::Size size_{1280, 480};
  cv::VideoWriter writer_;
  std::unique_ptr<ChaseCamera> chase_;
  const World* chase_world_{nullptr};
  int frames_{0};
};

}  // namespace vigo
