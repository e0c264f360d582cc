// The depth buffer read back from OpenGL to z-depth in metres, with the stereo noise model.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "sensors/depth_noise.h"

namespace vigo {

struct DepthConversion {
  int width{0}, height{0};
  double near_m{0.0}, far_m{0.0};              // the frustum's clip distances
  float min_range_m{0.0f}, max_range_m{0.0f};  // valid z-depth range (else 0)
  double fx{0.0};                              // focal length (px), for the noise model
};

// `buffer`: width x height depth values as glReadPixels returns them for GL_UNSIGNED_INT or
// GL_UNSIGNED_INT_24_8 from a 24-bit depth buffer (rows bottom-up; the 24 bits in the high
// bits, the low byte ignored). Writes `depth_m`
// (rows top-down) and applies the noise if enabled, drawing from `rng`.
//
// Bit for bit what the float read-back gives followed by the scalar conversion and
// applyDepthNoise: the buffer value is Mesa's float b = (float)(d24 * (1.0 / 0xffffff)),
// z = (float)(n f / (f - b (f - n))) in double where b < 1, 0 outside the valid range, and
// the noise consumes the generator's words in the same order. With AVX2 (checked at run
// time) both steps run 8 pixels at a time in one pass, with the same IEEE operations in the
// same order (no FMA); otherwise, and with dropout, the scalar code does it.
void depthBufferToMetres(const std::uint32_t* buffer, const DepthConversion& conv,
                         const DepthNoiseConfig& noise, Rng& rng, std::vector<float>& depth_m);

// The scalar reference path (tests compare the two).
void depthBufferToMetresScalar(const std::uint32_t* buffer, const DepthConversion& conv,
                               const DepthNoiseConfig& noise, Rng& rng,
                               std::vector<float>& depth_m);

}  // namespace vigo
