// Pictures of one episode, first the map: a top-down PNG of the environment with the static
// obstacles, the moving obstacles' paths, the flown trajectory coloured by speed, the goals
// and the outcome. Fixed scale and deterministic: the same inputs give the same bytes.
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/episode_result.h"
#include "runner/episode_runner.h"
#include "sim/scenario.h"

namespace vigo {

// A picture could not be written: which file, and why.
class PictureError : public std::runtime_error {
 public:
  PictureError(const std::string& file, const std::string& reason)
      : std::runtime_error(file + ": " + reason), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

struct MapStyle {
  double pixels_per_metre{40.0};
  double margin_m{0.5};       // around the environment's bounds
  double speed_max_mps{0.0};  // top of the colour scale; 0 = the trace's top speed
  double mover_path_step_s{0.05};
  int trajectory_thickness_px{3};
};

// The colour scale of the flown trajectory (BGR), speed in [0, vmax].
cv::Vec3b speedColour(double speed_mps, double vmax_mps);

class EpisodeMapRenderer {
 public:
  explicit EpisodeMapRenderer(const EnvironmentSpec& env, MapStyle style = {});

  // The picture (BGR). `movers` are the episode's moving obstacles (World::movers(), or
  // instantiateMovingObstacles as EpisodeRunner calls it); their paths are drawn from t = 0 to
  // the end of the trace.
  cv::Mat render(const std::vector<MovingObstacle>& movers, const EpisodeTrace& trace,
                 const EpisodeResult& result) const;

  // Geometry of the picture: its size and where a world point (x, y) lands (x right, y up).
  cv::Size size() const { return size_; }
  cv::Point2d toPixel(double x, double y) const;
  static constexpr int kCaptionHeightPx = 26;
  static constexpr int kColourBarWidthPx = 90;

 private:
  EnvironmentSpec env_;
  MapStyle style_;
  cv::Size size_;
  cv::Rect plot_;  // the map area inside the picture
};

// Render the map and write it as a PNG. Throws PictureError naming the file when it cannot be
// written.
void writeEpisodeMap(const EnvironmentSpec& env, const std::vector<MovingObstacle>& movers,
                     const EpisodeTrace& trace, const EpisodeResult& result,
                     const std::string& png_path, const MapStyle& style = {});

// PNG bytes of a picture, written with fixed settings (same image, same bytes).
std::vector<unsigned char> encodePng(const cv::Mat& image);

}  // namespace vigo
