#pragma once
// Random numbers keyed by (seed, pixel, sample, dimension), never by thread: each value is
// a hash of its key, so a pixel's samples are the same whichever thread renders it and in
// whatever order. SplitMix64's finaliser is the hash (it passes BigCrush as a counter-based
// generator).
#include <cstdint>

namespace brt {

inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint64_t stream, std::uint64_t sample)
      : key_(mix64(mix64(mix64(seed) ^ stream) ^ sample)) {}

  // Uniform in [0, 1): the next dimension of this sample's stream.
  double next() { return static_cast<double>(mix64(key_ ^ mix64(dimension_++)) >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t key_;
  std::uint64_t dimension_ = 0;
};

}  // namespace brt
