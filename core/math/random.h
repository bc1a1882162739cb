#pragma once
// SplitMix64: the one portable random stream of the project (std:: distributions differ
// between standard libraries, so they would make results depend on the platform). Its
// finaliser is also a good hash of a counter (it passes BigCrush that way), which is what
// keyed streams (trace/sampler.h) use.
#include <cstdint>

namespace brt {

constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

constexpr std::uint64_t splitmix64_finalize(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One SplitMix64 step from state z (the hash of a counter).
constexpr std::uint64_t mix64(std::uint64_t z) { return splitmix64_finalize(z + kGoldenGamma); }

// The top 53 bits as a double in [0, 1).
inline double unit_double(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// A sequential stream: uniform() advances the state by the golden gamma.
struct SplitMix64 {
  std::uint64_t state;
  double uniform() {
    state += kGoldenGamma;
    return unit_double(splitmix64_finalize(state));
  }
};

}  // namespace brt
