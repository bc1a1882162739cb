#pragma once
// Random numbers keyed by (seed, pixel, sample, dimension), never by thread: each value is
// a hash of its key, so a pixel's samples are the same whichever thread renders it and in
// whatever order. SplitMix64's finaliser is the hash (it passes BigCrush as a counter-based
// generator).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/math/random.h"

namespace brt {

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint64_t stream, std::uint64_t sample)
      : key_(mix64(mix64(mix64(seed) ^ stream) ^ sample)) {}

  // Uniform in [0, 1): the next dimension of this sample's stream.
  double next() {
    const std::uint64_t d = dimension_ < kTabulated ? kDimensionHashes[dimension_] : mix64(dimension_);
    ++dimension_;
    return unit_double(mix64(key_ ^ d));
  }

 private:
  // mix64 of the first dimensions, computed once: every camera sample draws two, every
  // path vertex a few more (the same values as computing them).
  static constexpr std::size_t kTabulated = 16;
  static constexpr std::array<std::uint64_t, kTabulated> kDimensionHashes = [] {
    std::array<std::uint64_t, kTabulated> t{};
    for (std::size_t i = 0; i < kTabulated; ++i) t[i] = mix64(i);
    return t;
  }();
  std::uint64_t key_;
  std::uint64_t dimension_ = 0;
};

}  // namespace brt
