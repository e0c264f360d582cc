// Stereo depth noise of an Intel RealSense D435i-like sensor, seeded.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rng.h"

namespace vigo {

struct DepthNoiseConfig {
  bool enabled{true};
  double baseline_m{0.05};   // stereo baseline b
  double subpixel_px{0.08};  // disparity noise sigma_d
  double dropout_prob{0.0};  // per-pixel probability of an invalid reading
};

// sigma(z) = z^2 * sigma_d / (f * b): axial noise of a stereo depth camera.
inline double stereoDepthSigma(double z, double f_px, const DepthNoiseConfig& c) {
  return z * z * c.subpixel_px / (f_px * c.baseline_m);
}

// The noise draws a standard normal variate as one of 4096 equal-probability bin centres,
// indexed by 12 random bits; five draws come from one 64-bit word of the generator.
constexpr int kDepthNoiseBits = 12;
constexpr int kDepthNoiseBins = 1 << kDepthNoiseBits;
constexpr int kDepthNoiseDrawsPerWord = 64 / kDepthNoiseBits;
const float* depthNoiseNormalTable();  // kDepthNoiseBins quantiles

// Perturb a depth image in place; invalid pixels (0) stay invalid. Pixels leaving
// [min_range, max_range] become invalid.
void applyDepthNoise(std::vector<float>& depth_m, double f_px, double min_range, double max_range,
                     const DepthNoiseConfig& config, Rng& rng);

}  // namespace vigo
