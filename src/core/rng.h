// Seeded random numbers. The only source of randomness in the project: every generator is
// created from an explicit seed, and the distributions are implemented here (not taken from
// <random>) so that the same seed gives the same numbers with any standard library.
#pragma once

#include <cstdint>
#include <string_view>

namespace vigo {

// splitmix64 step: used to derive independent child seeds from a parent seed.
std::uint64_t splitmix64(std::uint64_t x);

// Derive a child seed from a parent seed and a label (e.g. "forest", "noise", run index).
std::uint64_t deriveSeed(std::uint64_t parent, std::string_view label);
std::uint64_t deriveSeed(std::uint64_t parent, std::uint64_t index);

// xoshiro256** generator with portable uniform and normal draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next() {  // inline: the depth noise takes one word per five pixels
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double uniform01();                    // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  int uniformInt(int lo, int hi);        // [lo, hi] inclusive
  double normal();                       // standard normal (Box-Muller, cached pair)
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  bool has_spare_{false};
  double spare_{0.0};
};

}  // namespace vigo
