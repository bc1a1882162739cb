#pragma once
// Random numbers keyed by (seed, pixel, sample, dimension), never by thread: each value is
// a hash of its key, so a pixel's samples are the same whichever thread renders it and in
// whatever order. SplitMix64's finaliser is the hash (it passes BigCrush as a counter-based
// generator).
#include <cstdint>

#include "core/math/random.h"

namespace brt {

class Sampler {
 public:
  Sampler(std::uint64_t seed, std::uint64_t stream, std::uint64_t sample)
      : key_(mix64(mix64(mix64(seed) ^ stream) ^ sample)) {}

  // Uniform in [0, 1): the next dimension of this sample's stream.
  double next() { return unit_double(mix64(key_ ^ mix64(dimension_++))); }

 private:
  std::uint64_t key_;
  std::uint64_t dimension_ = 0;
};

}  // namespace brt
