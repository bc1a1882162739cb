#pragma once
// The one tile-coordinate convention every part of brt uses (docs/design.md, "Bi-scale
// conventions").
//  - Tile space: the tile is the cell [0, 1) x [0, 1) of the x-z plane, +Y its normal, its
//    geometry between the shell's bottom and top (TileSource). Tile coordinates (s, t) are
//    (x, z) wrapped to [0, 1).
//  - On a surface: (s, t) = wrap(uv / tile_size); uv are world lengths (brt-compress mesh).
//    The local frame is (T, N, B): tangent T along dp/du, N the shading normal, bitangent
//    B = handedness * (N x T) along dp/dv (core/geometry/triangle_mesh.h compute_tangents).
//    Tile x maps to T, tile y to N and tile z to B; a point at tile height y lies at depth
//    (shell_top - y) * tile_size below the surface.
//  - Tile images (BTF and VOTF texels, height fields): texel (i, j), column i and row j
//    counted from the image's top, is centred at tile coordinates ((i + 0.5) / W, (j + 0.5) / H).
#include <cmath>

#include "core/math/vec3.h"

namespace brt {

// x wrapped to [0, 1) (never 1 itself, also for tiny negative x).
inline double wrap_unit(double x) {
  const double w = x - std::floor(x);
  return w < 1 ? w : 0;
}

struct TileCoordinates {
  double s = 0, t = 0;
};

inline TileCoordinates tile_coordinates(double u, double v, double tile_size) {
  return {wrap_unit(u / tile_size), wrap_unit(v / tile_size)};
}

// The texel holding tile coordinate c along an axis of `texels` texels.
inline int texel_index(double c, int texels) {
  const int i = static_cast<int>(std::floor(wrap_unit(c) * texels));
  return i < texels ? i : texels - 1;
}

// Centre of texel i along an axis of `texels` texels, in tile coordinates.
inline double texel_centre(int i, int texels) { return (i + 0.5) / texels; }

// The tile frame (T, N, handedness) of a surface point from its normal, tangent and
// handedness as interpolated there: N made unit, T made orthogonal to it and unit (any
// perpendicular where the tangent is missing or along the normal), the handedness a sign.
// The one rule of the plugin, the path tracer and the transfer, at vertices and at hits.
struct TileFrame {
  Vec3 normal, tangent;
  double handedness = 1;
};
inline TileFrame tile_frame(Vec3 normal, Vec3 tangent, double handedness) {
  TileFrame f;
  f.normal = normalized(normal);
  const Vec3 ortho = tangent - dot(tangent, f.normal) * f.normal;
  const double ortho_length = length(ortho);  // one square root, not two (every hit asks)
  f.tangent = ortho_length > 1e-12 ? (1 / ortho_length) * ortho : any_perpendicular(f.normal);
  f.handedness = handedness < 0 ? -1 : 1;
  return f;
}

// A world direction in the tile frame of a surface point (x along T, y along N, z along B).
inline Vec3 to_tile_frame(Vec3 d, Vec3 tangent, Vec3 normal, double handedness) {
  const Vec3 b = handedness * cross(normal, tangent);
  return {dot(d, tangent), dot(d, normal), dot(d, b)};
}

}  // namespace brt
