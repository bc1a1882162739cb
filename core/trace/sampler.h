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
  Sampler(std::uint64_t seed, std::uint64_t stream, std::uint64_t sample) : Sampler(SeedKey(seed), stream, sample) {}
  // The seed's part of the key, for many samplers of one seed (a frame's pixels): hashed
  // once, the same streams.
  struct SeedKey {
    explicit SeedKey(std::uint64_t seed) : hash(mix64(seed)) {}
    std::uint64_t hash;
  };
  Sampler(SeedKey seed, std::uint64_t stream, std::uint64_t sample) : key_(mix64(mix64(seed.hash ^ stream) ^ sample)) {}
  Sampler() = default;  // a slot of an array, assigned a sampler before use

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
  std::uint64_t key_ = 0;
  std::uint64_t dimension_ = 0;
};

}  // namespace brt
