#pragma once
// The topology brt-compress mesh works on: one vertex per position (welded), its edges,
// and the checks an automatic atlas needs (manifold edges, no degenerate triangles).
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

using Edge = std::pair<std::uint32_t, std::uint32_t>;  // (lower, higher) vertex index

inline Edge edge_of(std::uint32_t a, std::uint32_t b) { return a < b ? Edge{a, b} : Edge{b, a}; }

// Edge -> the triangles that have it.
std::map<Edge, std::vector<std::uint32_t>> edge_triangles(const TriangleMesh& mesh);

// Vertices with bit-identical positions merged (attributes other than positions dropped);
// `welded_of` receives each input vertex's welded index.
TriangleMesh weld_positions(const TriangleMesh& mesh, std::vector<std::uint32_t>& welded_of);

// The inverse of a split: one vertex per welded index (positions only), the triangles
// of `split` re-indexed through welded_of.
TriangleMesh welded_surface(const TriangleMesh& split, const std::vector<std::uint32_t>& welded_of);

// Triangles with zero area (repeated or collinear corners) removed; returns how many.
std::size_t remove_degenerate_triangles(TriangleMesh& mesh);

// Throws brt::Error naming `source`, the count and the first edge when an edge has more
// than two triangles.
void check_manifold(const TriangleMesh& mesh, const std::string& source);

// Whether the surface bounds one convex body: with corners at the same position welded (uv
// seams split vertices, not the surface), no triangle of zero area, every edge shared by
// exactly two triangles, all triangles connected, and each triangle's neighbour across an
// edge on or below its plane (within 1e-9 of the mesh's extent). A ray leaving such a
// surface above its tangent plane never meets it again: the transfer of a lone convex
// object needs no visibility rays and has no bounces.
bool is_closed_convex(const TriangleMesh& mesh);

}  // namespace brt
