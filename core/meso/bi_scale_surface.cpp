#include "core/meso/bi_scale_surface.h"

#include "core/meso/tile_coordinates.h"

namespace brt {

BiScaleSurface::BiScaleSurface(SurfaceArrays arrays, double tile_size, const MaterialEvaluator& material)
    : vertices_(arrays.vertex_count), indices_(arrays.indices), tile_size_(tile_size), material_(material) {
  for (std::size_t v = 0; v < arrays.vertex_count; ++v) {
    Vertex& r = vertices_[v];
    std::copy_n(arrays.normals + 3 * v, 3, r.normal);
    std::copy_n(arrays.tangents + 4 * v, 4, r.tangent);
    std::copy_n(arrays.uvs + 2 * v, 2, r.uv);
  }
}

SurfacePoint BiScaleSurface::point(std::uint32_t triangle, double b1, double b2) const {
  const std::uint32_t* i = &indices_[3 * triangle];
  const double w[3] = {1 - b1 - b2, b1, b2};
  Vec3 n{}, t{};
  double u = 0, v = 0, handedness = 0;
  for (int k = 0; k < 3; ++k) {
    const Vertex& c = vertices_[i[k]];
    n = n + w[k] * Vec3{c.normal[0], c.normal[1], c.normal[2]};
    t = t + w[k] * Vec3{c.tangent[0], c.tangent[1], c.tangent[2]};
    handedness += w[k] * c.tangent[3];
    u += w[k] * c.uv[0];
    v += w[k] * c.uv[1];
  }
  const TileFrame frame = tile_frame(n, t, handedness);
  SurfacePoint p;
  p.normal = frame.normal;
  p.tangent = frame.tangent;
  p.handedness = frame.handedness;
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
