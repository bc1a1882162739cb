#pragma once
// Explicit meso-geometry over a macro surface (the ground truth of docs/design.md): for
// each macro triangle, the tile copies overlapping its footprint in tile coordinates are
// clipped to the footprint and mapped through the triangle: a tile point (x, y, z) lands
// at the triangle's barycentric interpolation p of positions at (x, z) * tile_size in uv,
// moved down by depth (shell_top - y) * tile_size along the interpolated unit normal n.
// Intersections are computed from canonically ordered endpoints and points on a macro edge
// are interpolated along that edge, so inside a chart both triangles of an edge produce
// bit-identical points there: the mapped surface has no cracks where the uvs are
// continuous. Across chart seams the pattern jumps, as in any atlas.
#include <cstdint>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

struct ShellMappingOptions {
  double tile_size = 1;  // world length of one tile (uv units per tile)
  double shell_top = 0;  // tile height of the macro surface (TileSource::shell_top)
  // Refuse to build more triangles than this (a tile size far too small for the object).
  std::size_t max_triangles = 200'000'000;
  bool record_edges = false;  // fill ShellMapping::vertex_edge and macro_triangle (tests)
};

struct ShellMapping {
  TriangleMesh mesh;                      // world space, with shading normals (the tile's, transformed)
  std::size_t tile_copies = 0;            // (macro triangle, tile cell) pairs visited
  std::size_t degenerate_footprints = 0;  // macro triangles with zero uv area (skipped)
  // With record_edges: per output vertex, the macro edge it lies on as (lo << 32 | hi) of
  // its macro vertex indices, or UINT64_MAX; per output triangle, its macro triangle.
  std::vector<std::uint64_t> vertex_edge;
  std::vector<std::uint32_t> macro_triangle;
};

// `macro`: world space with uvs (world lengths) and normals; `tile`: in tile units (cell
// [0, 1)^2 of x-z; geometry outside the cell is clipped away). Throws brt::Error when the
// macro mesh has no uvs or normals, the tile size is not positive and finite, or the
// result would exceed max_triangles.
ShellMapping map_tile_over_surface(const TriangleMesh& macro, const TriangleMesh& tile,
                                   const ShellMappingOptions& options);

}  // namespace brt
