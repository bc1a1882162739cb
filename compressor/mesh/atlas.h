#pragma once
// Automatic surface atlas for meshes without uvs: charts of bounded normal deviation grown
// over manifold edges, each flattened by least squares conformal maps (LSCM, Lévy et al.
// 2002) and scaled so that uv are world lengths (uv area = surface area). A chart whose
// map flips a triangle is split again with half the angle. No packing: tile coordinates
// are periodic, so charts may overlap in uv.
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

struct Atlas {
  TriangleMesh mesh;                     // split along chart seams, with uvs and normals
  std::vector<std::uint32_t> welded_of;  // per output vertex, its vertex in the input
  std::vector<std::uint32_t> chart;      // per triangle
  std::size_t charts = 0;
};

// `welded`: one vertex per position, manifold, no degenerate triangles, with normals.
Atlas build_atlas(const TriangleMesh& welded, double max_chart_angle_degrees);

// LSCM of one connected set of triangles of `mesh` (indices into its triangles): uv per
// vertex of `mesh` (only the set's vertices are written), world scale, two vertices
// pinned. Returns false when a triangle's uv orientation is flipped.
bool lscm(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles, std::vector<double>& uv);

}  // namespace brt
