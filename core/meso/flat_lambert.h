#pragma once
// A Lambert surface as a bi-scale material of rank one (docs/design.md, "The transfer"):
// its light basis is one row, cos theta, and its light weights albedo / pi per channel, so
// B = albedo cos theta / pi. With that basis a vertex's precomputed radiance r_p is the
// irradiance per channel, and a hit shades as albedo / pi times r_p interpolated over its
// triangle. The transfer precompute and the plugin take a Lambert object part only
// through this.
#include <algorithm>
#include <cstddef>

#include "core/math/constants.h"
#include "core/math/vec3.h"

namespace brt {

struct FlatLambert {
  Rgb albedo;

  static constexpr std::size_t kLightBasisSize = 1;
  // The light basis at a tile-frame light direction (y = cos theta): light from below
  // reaches nothing.
  static float light_basis(Vec3 light) { return static_cast<float>(std::max(0.0, light.y)); }
  // 3 x kLightBasisSize, channel-major.
  void light_weights(float* out) const {
    out[0] = static_cast<float>(albedo.r / kPi);
    out[1] = static_cast<float>(albedo.g / kPi);
    out[2] = static_cast<float>(albedo.b / kPi);
  }
  // The radiance of a hit from its triangle's corner radiances (each 3 x kLightBasisSize:
  // the irradiance per channel) and barycentrics; never below zero.
  Rgb shade(const float* const corners[3], const double corner_weights[3]) const {
    const double a[3] = {albedo.r, albedo.g, albedo.b};
    double out[3];
    for (int ch = 0; ch < 3; ++ch) {
      double e = 0;
      for (int j = 0; j < 3; ++j) e += corner_weights[j] * corners[j][ch];
      out[ch] = std::max(0.0, a[ch] / kPi * e);
    }
    return {out[0], out[1], out[2]};
  }
  bool grey() const { return albedo.r == albedo.g && albedo.r == albedo.b; }
};

}  // namespace brt
