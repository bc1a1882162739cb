#pragma once
// Where a ray leaving a surface starts: Wächter and Binder, "A Fast and Robust Method for
// Avoiding Self-Intersection" (Ray Tracing Gems, 2019). The point moves off the surface
// along the normal by a fixed number of float32 ulps of each coordinate (the precision of
// Embree's ray origins and of positions interpolated from float vertices), and, for
// coordinates near 0 where ulps vanish, by a small amount relative to `scene_scale` (the
// largest coordinate magnitude of the scene; the paper fixes it at 1). Unlike a fixed
// distance, this holds for geometry of any scale: a tile of 1e-5 units neither leaks nor
// shadows itself.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/math/vec3.h"

namespace brt {

inline Vec3 offset_ray_origin(Vec3 p, Vec3 n, double scene_scale = 1) {
  constexpr float kIntScale = 256;
  const double origin = scene_scale / 32, float_scale = scene_scale / 65536;
  const double pc[3] = {p.x, p.y, p.z}, nc[3] = {n.x, n.y, n.z};
  double out[3];
  for (int c = 0; c < 3; ++c) {
    const float pf = static_cast<float>(pc[c]);
    const auto ulps = static_cast<std::int32_t>(kIntScale * static_cast<float>(nc[c]));
    std::int32_t bits;
    std::memcpy(&bits, &pf, sizeof bits);
    bits += pf < 0 ? -ulps : ulps;
    float moved;
    std::memcpy(&moved, &bits, sizeof moved);
    out[c] = std::fabs(pf) < origin ? pc[c] + float_scale * nc[c] : moved;
  }
  return {out[0], out[1], out[2]};
}

}  // namespace brt
