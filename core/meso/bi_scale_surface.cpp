#include "core/meso/bi_scale_surface.h"

#include "core/meso/tile_coordinates.h"

namespace brt {

SurfacePoint BiScaleSurface::point(std::uint32_t triangle, double b1, double b2) const {
  const std::uint32_t* i = &a_.indices[3 * triangle];
  const double w[3] = {1 - b1 - b2, b1, b2};
  Vec3 n{}, t{};
  double u = 0, v = 0, handedness = 0;
  for (int k = 0; k < 3; ++k) {
    const float* nk = &a_.normals[3 * i[k]];
    const float* tk = &a_.tangents[4 * i[k]];
    n = n + w[k] * Vec3{nk[0], nk[1], nk[2]};
    t = t + w[k] * Vec3{tk[0], tk[1], tk[2]};
    handedness += w[k] * tk[3];
    u += w[k] * a_.uvs[2 * i[k]];
    v += w[k] * a_.uvs[2 * i[k] + 1];
  }
  SurfacePoint p;
  p.normal = normalized(n);
  const Vec3 ortho = t - dot(t, p.normal) * p.normal;
  const double ortho_length = length(ortho);  // one square root, not two (every hit asks)
  p.tangent = ortho_length > 1e-12 ? (1 / ortho_length) * ortho : any_perpendicular(p.normal);
  p.handedness = handedness < 0 ? -1 : 1;
  const TileCoordinates tc = tile_coordinates(u, v, tile_size_);
  p.s = tc.s;
  p.t = tc.t;
  return p;
}

bool BiScaleSurface::stops(std::uint32_t triangle, double b1, double b2, Vec3 direction, Lookup* lookup) const {
  const SurfacePoint p = point(triangle, b1, b2);
  const Vec3 view = dot(direction, p.normal) < 0 ? -1.0 * direction : direction;
  const DirectionWeights w = material_.view_weights(to_tile_frame(view, p.tangent, p.normal, p.handedness));
  if (lookup) *lookup = {p, w};
  return material_.signed_distance(w, p.s, p.t) > 0;  // covered
}

double BiScaleSurface::coverage(std::uint32_t triangle, double b1, double b2, Vec3 direction, double footprint,
                                Lookup* lookup) const {
  const SurfacePoint p = point(triangle, b1, b2);
  const Vec3 view =
      to_tile_frame(dot(direction, p.normal) < 0 ? -1.0 * direction : direction, p.tangent, p.normal, p.handedness);
  const DirectionWeights w = material_.view_weights(view);
  if (lookup) *lookup = {p, w};
  return material_.coverage(w, p.s, p.t, footprint_texels(view, footprint));
}

}  // namespace brt
