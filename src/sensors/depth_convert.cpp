#include "sensors/depth_convert.h"

#include <immintrin.h>

#include <array>
#include <cstring>
#include <limits>

namespace vigo {

namespace {

// Mesa's unpack of a Z24 depth value to float (format_unpack: (z >> 8) * (1.0 / 0xffffff)
// in double, rounded to float). glReadPixels with GL_UNSIGNED_INT returns the 24 bits in
// the high bits of each word.
inline float bufferValue(std::uint32_t u) {
  const double scale = 1.0 / static_cast<double>(0xffffff);
  return static_cast<float>((u >> 8) * scale);
}

// z-depth of a buffer value below 1 (1 means nothing was hit), before the range test.
inline float zDepth(float b, double nf, double f, double fmn) {
  return static_cast<float>(nf / (f - static_cast<double>(b) * fmn));
}

inline float toMetres(float b, double nf, double f, double fmn, float zmin, float zmax) {
  float z = 0.0f;
  if (b < 1.0f) {
    z = zDepth(b, nf, f, fmn);
    if (z < zmin || z > zmax) z = 0.0f;
  }
  return z;
}

void convertScalar(const std::uint32_t* buffer, const DepthConversion& c, float* out) {
  const double nf = c.near_m * c.far_m, f = c.far_m, fmn = c.far_m - c.near_m;
  for (int row = 0; row < c.height; ++row) {
    const std::uint32_t* src = buffer + static_cast<std::size_t>(c.height - 1 - row) * c.width;
    float* dst = out + static_cast<std::size_t>(row) * c.width;
    for (int col = 0; col < c.width; ++col)
      dst[col] = toMetres(bufferValue(src[col]), nf, f, fmn, c.min_range_m, c.max_range_m);
  }
}

// The 24-bit buffer values whose z-depth is valid form one interval [lo, hi]: the value to
// z-depth map is monotone (each rounded step of it is), so binary search finds the ends on
// the scalar conversion's own arithmetic. lo > hi when no value is valid.
struct ValidBufferRange {
  std::int32_t lo{1}, hi{0};
};
ValidBufferRange validBufferRange(const DepthConversion& c) {
  const double nf = c.near_m * c.far_m, f = c.far_m, fmn = c.far_m - c.near_m;
  // z-depth rising with the buffer value, "nothing hit" (b = 1) beyond every depth. Valid are
  // the values from the first that reaches min_range to the last that is not past max_range.
  const auto zAt = [&](std::uint32_t d24) {
    const float b = bufferValue(d24 << 8);
    return b < 1.0f ? zDepth(b, nf, f, fmn) : std::numeric_limits<float>::infinity();
  };
  // The first 24-bit value in [0, 2^24] for which `past` holds (past is monotone).
  const auto firstWhere = [](auto past) {
    std::uint32_t a = 0, b = 0x1000000;
    while (a < b) {
      const std::uint32_t m = a + (b - a) / 2;
      if (past(m))
        b = m;
      else
        a = m + 1;
    }
    return a;
  };
  const std::uint32_t first = firstWhere([&](std::uint32_t d) { return zAt(d) >= c.min_range_m; });
  const std::uint32_t a = firstWhere([&](std::uint32_t d) { return zAt(d) > c.max_range_m; });
  ValidBufferRange r;
  if (first < a) {  // zAt within [min_range, max_range], so finite: b < 1
    r.lo = static_cast<std::int32_t>(first);
    r.hi = static_cast<std::int32_t>(a - 1);
  }
  return r;
}

// For a lane mask m of 8 pixels, lane i's rank among the set lanes (the expand permutation).
struct ExpandTable {
  alignas(32) std::int32_t idx[256][8];
  ExpandTable() {
    for (int m = 0; m < 256; ++m) {
      int r = 0;
      for (int i = 0; i < 8; ++i) idx[m][i] = (m >> i) & 1 ? r++ : 0;
    }
  }
};
const ExpandTable& expandTable() {
  static const ExpandTable t;
  return t;
}

// The normal draws of the valid pixels in order, unpacked from the generator's words only as
// far as needed: exactly ceil(valid pixels / 5) words per frame, as applyDepthNoise takes.
struct NoiseDraws {
  Rng& rng;
  const float* table;
  float* draws;  // capacity: pixels + 16
  long available{0};
  void ensure(long n) {
    while (available < n) {
      std::uint64_t bits = rng.next();
      for (int s = 0; s < kDepthNoiseDrawsPerWord; ++s) {
        draws[available++] = table[bits & (kDepthNoiseBins - 1)];
        bits >>= kDepthNoiseBits;
      }
    }
  }
};

// Four buffer values to metres (the scalar toMetres, lane by lane).
__attribute__((target("avx2"))) inline __m128 toMetres4(__m128i u, __m256d scale, __m256d nf,
                                                        __m256d fv, __m256d fmn, __m128 one,
                                                        __m128 zmin, __m128 zmax) {
  const __m128 b = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtepi32_pd(u), scale));
  const __m256d den = _mm256_sub_pd(fv, _mm256_mul_pd(_mm256_cvtps_pd(b), fmn));
  const __m128 z = _mm256_cvtpd_ps(_mm256_div_pd(nf, den));
  const __m128 keep =
      _mm_and_ps(_mm_cmplt_ps(b, one), _mm_and_ps(_mm_cmpge_ps(z, zmin), _mm_cmple_ps(z, zmax)));
  return _mm_and_ps(z, keep);
}

__attribute__((target("avx2,popcnt"))) void convertAvx2(const std::uint32_t* buffer,
                                                        const DepthConversion& c, NoiseDraws* noise,
                                                        float k, float* out) {
  const __m256d scale = _mm256_set1_pd(1.0 / static_cast<double>(0xffffff));
  const __m256d nf = _mm256_set1_pd(c.near_m * c.far_m), fv = _mm256_set1_pd(c.far_m);
  const __m256d fmn = _mm256_set1_pd(c.far_m - c.near_m);
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 zmin4 = _mm_set1_ps(c.min_range_m), zmax4 = _mm_set1_ps(c.max_range_m);
  const __m256 zmin = _mm256_set1_ps(c.min_range_m), zmax = _mm256_set1_ps(c.max_range_m);
  const __m256 zero = _mm256_setzero_ps(), kv = _mm256_set1_ps(k);
  const double nfs = c.near_m * c.far_m, fs = c.far_m, fmns = c.far_m - c.near_m;
  const ExpandTable& expand = expandTable();
  // Eight pixels that all lie outside the valid buffer values (nothing hit, too near or too
  // far) are 0 without the divisions.
  const ValidBufferRange range = validBufferRange(c);
  const __m256i range_lo = _mm256_set1_epi32(range.lo), range_hi = _mm256_set1_epi32(range.hi);
  long j = 0;  // valid pixels so far (noise draws used)
  for (int row = 0; row < c.height; ++row) {
    const std::uint32_t* src = buffer + static_cast<std::size_t>(c.height - 1 - row) * c.width;
    float* dst = out + static_cast<std::size_t>(row) * c.width;
    int col = 0;
    long valid_in_row = 0;
    for (; col + 8 <= c.width; col += 8) {
      const __m256i u =
          _mm256_srli_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(src + col)), 8);
      const __m256i outside =
          _mm256_or_si256(_mm256_cmpgt_epi32(range_lo, u), _mm256_cmpgt_epi32(u, range_hi));
      if (_mm256_movemask_epi8(outside) == -1) {
        _mm256_storeu_ps(dst + col, zero);
        continue;
      }
      const __m256 z = _mm256_set_m128(
          toMetres4(_mm256_extracti128_si256(u, 1), scale, nf, fv, fmn, one, zmin4, zmax4),
          toMetres4(_mm256_castsi256_si128(u), scale, nf, fv, fmn, one, zmin4, zmax4));
      valid_in_row += __builtin_popcount(
          static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(z, zero, _CMP_NLE_UQ))));
      _mm256_storeu_ps(dst + col, z);
    }
    for (; col < c.width; ++col) {
      dst[col] = toMetres(bufferValue(src[col]), nfs, fs, fmns, c.min_range_m, c.max_range_m);
      valid_in_row += !(dst[col] <= 0.0f);
    }
    if (!noise || valid_in_row == 0) continue;
    // applyDepthNoise on the row: every pixel with !(z <= 0) takes the next draw g,
    // z + g k z z, and becomes 0 outside [zmin, zmax]. The row's draws are unpacked first
    // (never more words than the pixels so far need), so the loop below only reads them.
    noise->ensure(j + valid_in_row);
    const float* draws = noise->draws;
    for (col = 0; col + 8 <= c.width; col += 8) {
      __m256 z = _mm256_loadu_ps(dst + col);
      const __m256 valid = _mm256_cmp_ps(z, zero, _CMP_NLE_UQ);
      const int m = _mm256_movemask_ps(valid);
      if (!m) continue;
      const __m256i idx = _mm256_load_si256(reinterpret_cast<const __m256i*>(expand.idx[m]));
      const __m256 g = _mm256_permutevar8x32_ps(_mm256_loadu_ps(draws + j), idx);
      const __m256 zn = _mm256_add_ps(z, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(g, kv), z), z));
      const __m256 out_of_range =
          _mm256_or_ps(_mm256_cmp_ps(zn, zmin, _CMP_LT_OQ), _mm256_cmp_ps(zn, zmax, _CMP_GT_OQ));
      z = _mm256_blendv_ps(z, _mm256_andnot_ps(out_of_range, zn), valid);
      j += __builtin_popcount(static_cast<unsigned>(m));
      _mm256_storeu_ps(dst + col, z);
    }
    for (; col < c.width; ++col) {
      const float z = dst[col];
      if (z <= 0.0f) continue;
      const float zn = z + draws[j++] * k * z * z;
      dst[col] = (zn < c.min_range_m || zn > c.max_range_m) ? 0.0f : zn;
    }
  }
}

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
  return yes;
}

}  // namespace

void depthBufferToMetresScalar(const std::uint32_t* buffer, const DepthConversion& conv,
                               const DepthNoiseConfig& noise, Rng& rng,
                               std::vector<float>& depth_m) {
  depth_m.resize(static_cast<std::size_t>(conv.width) * conv.height);
  convertScalar(buffer, conv, depth_m.data());
  applyDepthNoise(depth_m, conv.fx, conv.min_range_m, conv.max_range_m, noise, rng);
}

void depthBufferToMetres(const std::uint32_t* buffer, const DepthConversion& conv,
                         const DepthNoiseConfig& noise, Rng& rng, std::vector<float>& depth_m) {
  if (!haveAvx2() || (noise.enabled && noise.dropout_prob > 0.0)) {
    depthBufferToMetresScalar(buffer, conv, noise, rng, depth_m);
    return;
  }
  const std::size_t pixels = static_cast<std::size_t>(conv.width) * conv.height;
  depth_m.resize(pixels);
  if (!noise.enabled) {
    convertAvx2(buffer, conv, nullptr, 0.0f, depth_m.data());
    return;
  }
  thread_local std::vector<float> draws;
  if (draws.size() < pixels + 16) draws.assign(pixels + 16, 0.0f);
  NoiseDraws nd{rng, depthNoiseNormalTable(), draws.data()};
  // The same constant as applyDepthNoise.
  const float k = static_cast<float>(noise.subpixel_px / (conv.fx * noise.baseline_m));
  convertAvx2(buffer, conv, &nd, k, depth_m.data());
}

}  // namespace vigo
