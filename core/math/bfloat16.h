#pragma once
// bfloat16: a float's sign, exponent and top 7 mantissa bits (the upper half of its bits).
// Same range as float, relative rounding error at most 2^-9; widening back is a shift, so
// a loop over bfloat16 values vectorises with plain SSE2 unpacks. For tables read far more
// often than written, whose reads are bound by memory rather than arithmetic.
#include <cstdint>
#include <cstring>

namespace brt {

// Rounded to nearest, ties to even (finite input; the tables stored this way are).
inline std::uint16_t to_bfloat16(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, 4);
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<std::uint16_t>(u >> 16);
}

inline float from_bfloat16(std::uint16_t h) {
  const std::uint32_t u = std::uint32_t(h) << 16;
  float f = 0;
  std::memcpy(&f, &u, 4);
  return f;
}

// The largest relative error of to_bfloat16 (half a unit in the 8th significant bit).
constexpr double kBfloat16Epsilon = 1.0 / 512;

}  // namespace brt
