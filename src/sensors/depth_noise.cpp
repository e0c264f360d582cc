#include "sensors/depth_noise.h"

namespace vigo {

void applyDepthNoise(std::vector<float>& depth_m, double f_px, double min_range, double max_range,
                     const DepthNoiseConfig& config, Rng& rng) {
  if (!config.enabled) return;
  for (float& z : depth_m) {
    if (z <= 0.0f) continue;
    if (config.dropout_prob > 0.0 && rng.uniform01() < config.dropout_prob) {
      z = 0.0f;
      continue;
    }
    const double zn = z + rng.normal() * stereoDepthSigma(z, f_px, config);
    z = (zn < min_range || zn > max_range) ? 0.0f : static_cast<float>(zn);
  }
}

}  // namespace vigo
