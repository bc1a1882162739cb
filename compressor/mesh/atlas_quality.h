#pragma once
// How good a parametrisation is, as brt-compress mesh reports it: charts, seams, the
// conformal stretch of each triangle's map and flipped triangles.
#include <cstdint>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

struct AtlasQuality {
  std::size_t charts = 0;    // uv-connected components
  std::size_t flipped = 0;   // triangles whose uv orientation disagrees with their chart's (or zero uv area)
  double seam_fraction = 0;  // seam length / total edge length
  double stretch_mean = 0;   // area-weighted mean of sigma_max / sigma_min of the 3D -> uv Jacobian
  double stretch_p95 = 0;    // its area-weighted 95th percentile
  double uv_per_world = 0;   // sqrt(uv area / surface area): 1 for world-length uvs
  // Local uv length per world length, sqrt(sigma_max sigma_min): area-weighted 5th and
  // 95th percentiles (how much the tile size varies over the surface).
  double scale_p05 = 0, scale_p95 = 0;
};

// `mesh`: split along seams, with uvs; welded_of[v]: the vertex's position index (equal
// for the copies of a vertex on a seam).
AtlasQuality measure_atlas(const TriangleMesh& mesh, const std::vector<std::uint32_t>& welded_of);

}  // namespace brt
