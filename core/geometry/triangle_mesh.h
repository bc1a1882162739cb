#pragma once
// An indexed triangle mesh as every loader produces it and Embree consumes it: packed
// float arrays so they can be shared with Embree and the plugin ABI without copies.
#include <cstdint>
#include <string>
#include <vector>

#include "core/math/vec3.h"

namespace brt {

struct TriangleMesh {
  std::vector<float> positions;        // 3 per vertex
  std::vector<float> normals;          // 3 per vertex, or empty: shade with the face normal
  std::vector<float> uvs;              // 2 per vertex, or empty
  std::vector<std::uint32_t> indices;  // 3 per triangle
  // Per triangle index into material_names, or empty (one material for the mesh).
  std::vector<std::uint32_t> triangle_materials;
  std::vector<std::string> material_names;

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
  Vec3 position(std::size_t v) const { return {positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]}; }
  Vec3 normal(std::size_t v) const { return {normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]}; }
};

struct Bounds {
  Vec3 lo{1e300, 1e300, 1e300};
  Vec3 hi{-1e300, -1e300, -1e300};
  bool empty() const { return lo.x > hi.x; }
  Vec3 extent() const { return hi - lo; }
};

Bounds bounds_of(const TriangleMesh& mesh);

// The triangles `triangles` of `mesh` (in that order) and the vertices they use, renumbered
// in order of first use; no material table (the part has one material).
TriangleMesh submesh(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles);

// Area-weighted vertex normals, replacing any the mesh had.
void compute_vertex_normals(TriangleMesh& mesh);

// Per-vertex tangent frames (4 floats: tangent along +u and handedness), from the uvs
// when present, else any frame orthogonal to the normal. Requires normals.
std::vector<float> compute_tangents(const TriangleMesh& mesh);

// Coordinates beyond this are refused wherever meshes are read or made: Embree's rays and
// float32 vertices lose all precision long before Embree's own limit (1.8e18) is reached.
constexpr double kMaxCoordinate = 1e15;

// Throws brt::Error naming `source` and the vertex if an index is out of range, a value is
// not finite or a position lies beyond +-kMaxCoordinate.
void check_mesh(const TriangleMesh& mesh, const std::string& source);

}  // namespace brt
