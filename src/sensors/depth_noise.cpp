#include "sensors/depth_noise.h"

#include <array>
#include <cmath>

namespace vigo {

namespace {

// Standard normal quantiles at the centres of 4096 equal-probability bins. Drawing a bin
// index from 12 random bits gives a normal variate at a fraction of Box-Muller's cost; five
// draws come from one 64-bit word. Quantisation is far below the depth noise itself.
constexpr int kBits = kDepthNoiseBits;
constexpr int kBins = kDepthNoiseBins;

double inverseNormalCdf(double p) {
  // Bisection on the CDF expressed with erfc (bounded: 200 halvings).
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
    (cdf < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

const std::array<float, kBins>& normalTable() {
  static const std::array<float, kBins> table = [] {
    std::array<float, kBins> t{};
    for (int i = 0; i < kBins; ++i) t[i] = static_cast<float>(inverseNormalCdf((i + 0.5) / kBins));
    return t;
  }();
  return table;
}

}  // namespace

const float* depthNoiseNormalTable() { return normalTable().data(); }

void applyDepthNoise(std::vector<float>& depth_m, double f_px, double min_range, double max_range,
                     const DepthNoiseConfig& config, Rng& rng) {
  if (!config.enabled) return;
  const auto& table = normalTable();
  const float k = static_cast<float>(config.subpixel_px / (f_px * config.baseline_m));
  const float zmin = static_cast<float>(min_range), zmax = static_cast<float>(max_range);
  const bool dropout = config.dropout_prob > 0.0;
  std::uint64_t bits = 0;
  int left = 0;
  for (float& z : depth_m) {
    if (z <= 0.0f) continue;
    if (dropout && rng.uniform01() < config.dropout_prob) {
      z = 0.0f;
      continue;
    }
    if (left == 0) {
      bits = rng.next();
      left = 64 / kBits;
    }
    const float g = table[bits & (kBins - 1)];
    bits >>= kBits;
    --left;
    // sigma(z) = z^2 * sigma_d / (f * b)
    const float zn = z + g * k * z * z;
    z = (zn < zmin || zn > zmax) ? 0.0f : zn;
  }
}

}  // namespace vigo
