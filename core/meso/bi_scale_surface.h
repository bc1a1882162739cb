#pragma once
// A macro mesh carrying a bi-scale material, as every ray query sees it: the surface
// point of a hit (normal, tangent frame, tile coordinates) and the occlusion rule of
// Fig. 9.6 (docs/design.md): a hit stops a ray only where the material's VOTF says
// covered. The transfer precompute's Embree filter and the plugin's accept_hit both call
// stops(), so there is one rule. Plain arrays, so that the plugin can pass the ABI's mesh.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/meso/material_evaluation.h"

namespace brt {

struct SurfaceArrays {
  std::size_t vertex_count = 0;
  const float* normals = nullptr;          // 3 per vertex, unit
  const float* uvs = nullptr;              // 2 per vertex, world lengths
  const float* tangents = nullptr;         // 4 per vertex: tangent and handedness (compute_tangents)
  const std::uint32_t* indices = nullptr;  // kept by pointer: must outlive the surface
};

struct SurfacePoint {
  Vec3 normal, tangent;  // unit, orthogonal
  double handedness = 1;
  double s = 0, t = 0;  // tile coordinates
};

class BiScaleSurface {
 public:
  // Copies the per-vertex arrays (not the indices) into one record per vertex.
  BiScaleSurface(SurfaceArrays arrays, double tile_size, const MaterialEvaluator& material);

  // At barycentrics (b1, b2) of `triangle` (Embree's u, v).
  SurfacePoint point(std::uint32_t triangle, double b1, double b2) const;
  // Does a ray travelling along `direction` stop at this hit? The line crosses the shell
  // the same way whichever way it runs, so the VOTF is looked up for the view on the
  // surface's outer side of it. Pure: a hit reported twice gets the same answer.
  // `lookup`, when given, receives the point and the located view the test used.
  struct Lookup {
    SurfacePoint point;
    DirectionWeights view;  // the view on the outer side, among the material's view samples
  };
  bool stops(std::uint32_t triangle, double b1, double b2, Vec3 direction, Lookup* lookup = nullptr) const;
  // The fraction of a camera ray's pixel footprint the meso-structure covers
  // (MaterialEvaluator::coverage), `footprint` the footprint's world width across the ray
  // (distance times the pixel's angle). On the surface the footprint stretches by 1/cos
  // along the view's tilt and not across it; the width taken is the mean of the two
  // (cos clamped at 0.05). 0 exactly where the footprint misses the covered region.
  // `lookup` as for stops().
  double coverage(std::uint32_t triangle, double b1, double b2, Vec3 direction, double footprint,
                  Lookup* lookup = nullptr) const;
  // A footprint of world width `footprint` across a ray arriving from tile-frame direction
  // `view`, in the material's texels (the width coverage uses; shading picks its mip level
  // by it).
  double footprint_texels(Vec3 view, double footprint) const {
    return footprint * 0.5 * (1 + 1 / std::max(0.05, std::fabs(view.y))) / tile_size_ * material_.texels_across();
  }

  const MaterialEvaluator& material() const { return material_; }

 private:
  // A vertex's normal, tangent and handedness, and uv in one record: every hit reads all
  // three at its triangle's corners, one or two cache lines each instead of three (the
  // occlusion filter's point() was bound by those misses).
  struct Vertex {
    float normal[3], tangent[4], uv[2];
  };
  std::vector<Vertex> vertices_;
  const std::uint32_t* indices_;
  double tile_size_;
  const MaterialEvaluator& material_;
};

}  // namespace brt
