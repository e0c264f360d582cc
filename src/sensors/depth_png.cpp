#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "sensors/depth_camera.h"

namespace vigo {

void writeDepthPng(const DepthFrame& frame, const std::string& path) {
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  cv::Mat img(h, w, CV_16UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double mm = std::round(frame.at(u, v) * 1000.0);
      img.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(mm, 0.0, 65535.0));
    }
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace vigo
