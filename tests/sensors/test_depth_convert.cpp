// The depth buffer conversion: the fused (AVX2) path gives the same bits and leaves the noise
// generator in the same state as the scalar reference (conversion, then applyDepthNoise).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "sensors/depth_convert.h"

namespace vigo {

namespace {

// A buffer like the renderer's: 24-bit values in the high bits, the low byte the copy of the
// top bits that Mesa puts there, with runs of "nothing hit" (all ones) and of near and far
// values, and values at the edges of the valid range.
std::vector<std::uint32_t> syntheticBuffer(int w, int h, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint32_t> b(static_cast<std::size_t>(w) * h);
  std::uint32_t z = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i % 37 == 0) {
      const int kind = rng.uniformInt(0, 5);
      z = kind == 0 ? 0xffffffu : static_cast<std::uint32_t>(rng.uniformInt(0, 0xffffff));
      if (kind == 1) z = static_cast<std::uint32_t>(rng.uniformInt(0xbf0000, 0xffffff));
    } else if (z != 0xffffffu) {
      z = std::min<std::uint32_t>(0xfffffe, z + static_cast<std::uint32_t>(rng.uniformInt(0, 3)));
    }
    b[i] = (z << 8) | (z >> 16);
  }
  return b;
}

DepthConversion conversion(int w, int h) {
  DepthConversion c;
  c.width = w;
  c.height = h;
  c.near_m = 0.05;
  c.far_m = 50.0;
  c.min_range_m = 0.2f;
  c.max_range_m = 10.0f;
  c.fx = 386.2;
  return c;
}

void expectSameBits(const std::vector<float>& a, const std::vector<float>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
}

}  // namespace

TEST(DepthConvert, FastPathEqualsTheScalarPathBitForBit) {
  for (const int w : {640, 13}) {
    const int h = w == 640 ? 480 : 7;
    const DepthConversion c = conversion(w, h);
    for (const bool noisy : {false, true}) {
      DepthNoiseConfig n;
      n.enabled = noisy;
      Rng ra(9), rb(9);
      for (int frame = 0; frame < 3; ++frame) {
        const auto buf = syntheticBuffer(w, h, 100 + frame);
        std::vector<float> fast, ref;
        depthBufferToMetres(buf.data(), c, n, ra, fast);
        depthBufferToMetresScalar(buf.data(), c, n, rb, ref);
        expectSameBits(fast, ref);
      }
      EXPECT_EQ(ra.next(), rb.next());  // the same number of draws
    }
  }
}

TEST(DepthConvert, TheFastPathKeepsTheEndsOfTheValidRangeBitForBit) {
  // Every 24-bit value in a window around each end of the valid range (0.2 m and 10 m) and
  // at "nothing hit", in runs of eight: the fast path leaves out the divisions where all
  // eight values are invalid, and must find exactly the values the scalar path keeps.
  const int w = 640, h = 480;
  const DepthConversion c = conversion(w, h);
  const auto d24At = [&](double z) {  // the buffer value of z-depth z
    const double d = c.far_m * (z - c.near_m) / (z * (c.far_m - c.near_m));
    return static_cast<std::int64_t>(d * 0xffffff);
  };
  for (const std::int64_t centre : {d24At(0.2), d24At(10.0), std::int64_t{0xffffff}}) {
    std::vector<std::uint32_t> buf(static_cast<std::size_t>(w) * h);
    for (std::size_t i = 0; i < buf.size(); ++i) {
      const std::int64_t v =
          centre - static_cast<std::int64_t>(buf.size() / 2) + static_cast<std::int64_t>(i);
      const auto z = static_cast<std::uint32_t>(std::clamp<std::int64_t>(v, 0, 0xffffff));
      buf[i] = (z << 8) | (z >> 16);
    }
    DepthNoiseConfig n;
    n.enabled = false;
    Rng ra(1), rb(1);
    std::vector<float> fast, ref;
    depthBufferToMetres(buf.data(), c, n, ra, fast);
    depthBufferToMetresScalar(buf.data(), c, n, rb, ref);
    expectSameBits(fast, ref);
    const long valid = std::count_if(ref.begin(), ref.end(), [](float z) { return z > 0.0f; });
    EXPECT_GT(valid, 0) << centre;  // the window holds both kinds of value
    EXPECT_LT(valid, static_cast<long>(ref.size())) << centre;
  }
}

TEST(DepthConvert, TheFastPathEqualsTheScalarPathForEveryBufferValue) {
  // All 2^24 buffer values, in 640 x 480 frames: the fast path must give exactly the scalar
  // conversion's bits for every one of them, and 0 outside the valid range.
  const int w = 640, h = 480;
  const DepthConversion c = conversion(w, h);
  DepthNoiseConfig n;
  n.enabled = false;
  std::vector<std::uint32_t> buf(static_cast<std::size_t>(w) * h);
  std::vector<float> fast, ref;
  long differing = 0, valid = 0;
  for (std::uint32_t first = 0; first < 0x1000000u; first += static_cast<std::uint32_t>(w * h)) {
    for (std::size_t i = 0; i < buf.size(); ++i) {
      const std::uint32_t z =
          std::min<std::uint32_t>(0xffffffu, first + static_cast<std::uint32_t>(i));
      buf[i] = (z << 8) | (z >> 16);
    }
    Rng ra(1), rb(1);
    depthBufferToMetres(buf.data(), c, n, ra, fast);
    depthBufferToMetresScalar(buf.data(), c, n, rb, ref);
    for (std::size_t i = 0; i < ref.size(); ++i) {
      differing += std::memcmp(&fast[i], &ref[i], sizeof(float)) != 0;
      valid += ref[i] > 0.0f;
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(valid, 1000000);  // the 0.2-10 m range holds about 4 million values
}

TEST(DepthConvert, ConvertsTheBufferValueToZDepth) {
  const DepthConversion c = conversion(1, 2);
  const double b = 0.9;  // z = n f / (f - b (f - n))
  const auto d24 = static_cast<std::uint32_t>(b * 0xffffff + 0.5);
  const std::vector<std::uint32_t> buf{0xffffffffu, d24 << 8};  // bottom row first
  DepthNoiseConfig n;
  n.enabled = false;
  Rng rng(1);
  std::vector<float> out;
  depthBufferToMetres(buf.data(), c, n, rng, out);
  const float bf = static_cast<float>(d24 / static_cast<double>(0xffffff));
  EXPECT_FLOAT_EQ(out[0], static_cast<float>(0.05 * 50.0 / (50.0 - bf * 49.95)));
  EXPECT_EQ(out[1], 0.0f);  // nothing hit
}

}  // namespace vigo
