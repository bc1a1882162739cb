#pragma once
// 3x3 rotations, for turning lobe sets and environment maps.
#include "core/math/constants.h"
#include "core/math/vec3.h"

namespace brt {

struct Rotation {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  Vec3 apply(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }

  // Rodrigues' formula: rotation by `angle` radians about the unit vector `axis`.
  static Rotation axis_angle(Vec3 axis, double angle) {
    const Vec3 k = normalized(axis);
    const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    Rotation r;
    r.m[0][0] = t * k.x * k.x + c;
    r.m[0][1] = t * k.x * k.y - s * k.z;
    r.m[0][2] = t * k.x * k.z + s * k.y;
    r.m[1][0] = t * k.x * k.y + s * k.z;
    r.m[1][1] = t * k.y * k.y + c;
    r.m[1][2] = t * k.y * k.z - s * k.x;
    r.m[2][0] = t * k.x * k.z - s * k.y;
    r.m[2][1] = t * k.y * k.z + s * k.x;
    r.m[2][2] = t * k.z * k.z + c;
    return r;
  }

  // The environment's turn about +y (brt-render's environment rotation, --rotate-y,
  // --light-orbit and the plugin's rotate_y: one formula, so that they agree bit for bit).
  static Rotation about_y_degrees(double degrees) { return axis_angle({0, 1, 0}, degrees * kPi / 180); }
  // Row-major floats, as a plugin's brt_frame carries a rotation, and back.
  void to_floats(float out[9]) const {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[3 * i + j] = static_cast<float>(m[i][j]);
  }
  static Rotation from_floats(const float in[9]) {
    Rotation r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = in[3 * i + j];
    return r;
  }
};

}  // namespace brt
