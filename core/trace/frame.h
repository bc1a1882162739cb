#pragma once
// An orthonormal frame around a unit normal (Duff et al. 2017, branchless and continuous
// except across n.z = 0's sign), for moving directions into and out of BSDF space (z up).
#include <cmath>

#include "core/math/vec3.h"

namespace brt {

struct Frame {
  Vec3 s, t, n;

  explicit Frame(Vec3 normal) : n(normal) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z), b = n.x * n.y * a;
    s = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
  }
  Vec3 to_local(Vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
  Vec3 to_world(Vec3 v) const { return v.x * s + v.y * t + v.z * n; }
};

// The side of a surface a ray arrives on: the geometric normal turned towards wo (the
// direction back along the ray), the shading normal turned to the same side, and the
// shading frame around it. Both tracers shade two-sided surfaces this way.
struct SurfaceSide {
  Vec3 geometric_normal;
  Frame frame;
};

inline SurfaceSide surface_side(Vec3 geometric_normal, Vec3 shading_normal, Vec3 wo) {
  const Vec3 ng = dot(geometric_normal, wo) >= 0 ? geometric_normal : -geometric_normal;
  const Vec3 ns = dot(shading_normal, ng) >= 0 ? shading_normal : -shading_normal;
  return {ng, Frame(ns)};
}

}  // namespace brt
