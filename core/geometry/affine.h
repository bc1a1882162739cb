#pragma once
// Affine transforms of points, vectors and normals (3x3 linear part plus translation).
#include "core/math/constants.h"
#include "core/math/vec3.h"

namespace brt {

struct Affine {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 t{};

  Vec3 point(Vec3 p) const { return vector(p) + t; }
  Vec3 vector(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  double determinant() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
  // Normals transform by the inverse transpose; the cofactor matrix is that times the
  // determinant, which only changes the length (normalised by the caller) and, for
  // mirroring transforms, the sign (which keeps normals on the side the winding implies).
  Vec3 normal(Vec3 n) const {
    const double c[3][3] = {{m[1][1] * m[2][2] - m[1][2] * m[2][1], m[1][2] * m[2][0] - m[1][0] * m[2][2],
                             m[1][0] * m[2][1] - m[1][1] * m[2][0]},
                            {m[0][2] * m[2][1] - m[0][1] * m[2][2], m[0][0] * m[2][2] - m[0][2] * m[2][0],
                             m[0][1] * m[2][0] - m[0][0] * m[2][1]},
                            {m[0][1] * m[1][2] - m[0][2] * m[1][1], m[0][2] * m[1][0] - m[0][0] * m[1][2],
                             m[0][0] * m[1][1] - m[0][1] * m[1][0]}};
    return {c[0][0] * n.x + c[0][1] * n.y + c[0][2] * n.z, c[1][0] * n.x + c[1][1] * n.y + c[1][2] * n.z,
            c[2][0] * n.x + c[2][1] * n.y + c[2][2] * n.z};
  }
};

// a applied after b.
inline Affine compose(const Affine& a, const Affine& b) {
  Affine r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
  r.t = a.point(b.t);
  return r;
}

inline Affine translation(Vec3 t) {
  Affine a;
  a.t = t;
  return a;
}

inline Affine scaling(Vec3 s) {
  Affine a;
  a.m[0][0] = s.x;
  a.m[1][1] = s.y;
  a.m[2][2] = s.z;
  return a;
}

// Rotation by `degrees` about a unit axis (right-handed).
inline Affine rotation_about(Vec3 axis, double degrees) {
  const double a = degrees / kDegrees, c = std::cos(a), s = std::sin(a), k = 1 - c;
  const Vec3 u = normalized(axis);
  Affine r;
  r.m[0][0] = c + u.x * u.x * k;
  r.m[0][1] = u.x * u.y * k - u.z * s;
  r.m[0][2] = u.x * u.z * k + u.y * s;
  r.m[1][0] = u.y * u.x * k + u.z * s;
  r.m[1][1] = c + u.y * u.y * k;
  r.m[1][2] = u.y * u.z * k - u.x * s;
  r.m[2][0] = u.z * u.x * k - u.y * s;
  r.m[2][1] = u.z * u.y * k + u.x * s;
  r.m[2][2] = c + u.z * u.z * k;
  return r;
}

}  // namespace brt
