#include "compressor/mesh/mesh_topology.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "core/util/error.h"

namespace brt {

std::map<Edge, std::vector<std::uint32_t>> edge_triangles(const TriangleMesh& mesh) {
  std::map<Edge, std::vector<std::uint32_t>> edges;
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) edges[edge_of(mesh.indices[3 * t + k], mesh.indices[3 * t + (k + 1) % 3])].push_back(t);
  return edges;
}

TriangleMesh weld_positions(const TriangleMesh& mesh, std::vector<std::uint32_t>& welded_of) {
  std::map<std::array<float, 3>, std::uint32_t> index;
  TriangleMesh out;
  welded_of.resize(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const std::array<float, 3> p = {mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
    auto [it, added] = index.try_emplace(p, static_cast<std::uint32_t>(out.vertex_count()));
    if (added) out.positions.insert(out.positions.end(), p.begin(), p.end());
    welded_of[v] = it->second;
  }
  for (std::uint32_t i : mesh.indices) out.indices.push_back(welded_of[i]);
  out.triangle_materials = mesh.triangle_materials;
  out.material_names = mesh.material_names;
  return out;
}

bool is_closed_convex(const TriangleMesh& mesh) {
  if (mesh.triangle_count() < 4) return false;
  std::vector<std::uint32_t> welded_of;
  const TriangleMesh w = weld_positions(mesh, welded_of);
  const std::size_t n = w.triangle_count();
  std::vector<Vec3> normal(n);
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint32_t* i = &w.indices[3 * t];
    const Vec3 c = cross(w.position(i[1]) - w.position(i[0]), w.position(i[2]) - w.position(i[0]));
    if (!(length(c) > 0)) return false;
    normal[t] = normalized(c);
  }
  const Vec3 extent = bounds_of(w).extent();
  const double limit = 1e-9 * std::max({extent.x, extent.y, extent.z});
  // The corner of triangle t that is not on edge (a, b).
  auto opposite = [&](std::uint32_t t, const Edge& edge) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = w.indices[3 * t + k];
      if (v != edge.first && v != edge.second) return v;
    }
    return w.indices[3 * t];
  };
  std::vector<std::uint32_t> component(n);  // union-find over triangles sharing an edge
  for (std::uint32_t t = 0; t < n; ++t) component[t] = t;
  auto root = [&](std::uint32_t t) {
    while (component[t] != t) t = component[t] = component[component[t]];
    return t;
  };
  for (const auto& [edge, triangles] : edge_triangles(w)) {
    if (triangles.size() != 2) return false;
    const std::uint32_t f = triangles[0], g = triangles[1];
    const Vec3 at_f = w.position(w.indices[3 * f]), at_g = w.position(w.indices[3 * g]);
    if (dot(normal[f], w.position(opposite(g, edge)) - at_f) > limit ||
        dot(normal[g], w.position(opposite(f, edge)) - at_g) > limit)
      return false;
    component[root(f)] = root(g);
  }
  for (std::uint32_t t = 1; t < n; ++t)
    if (root(t) != root(0)) return false;
  return true;
}

TriangleMesh welded_surface(const TriangleMesh& split, const std::vector<std::uint32_t>& welded_of) {
  TriangleMesh welded;
  welded.positions.resize(3 * (*std::max_element(welded_of.begin(), welded_of.end()) + 1));
  for (std::size_t v = 0; v < split.vertex_count(); ++v)
    std::copy(&split.positions[3 * v], &split.positions[3 * v + 3], &welded.positions[3 * welded_of[v]]);
  for (std::uint32_t i : split.indices) welded.indices.push_back(welded_of[i]);
  return welded;
}

std::size_t remove_degenerate_triangles(TriangleMesh& mesh) {
  std::vector<std::uint32_t> kept, kept_materials;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* i = &mesh.indices[3 * t];
    const double area =
        length(cross(mesh.position(i[1]) - mesh.position(i[0]), mesh.position(i[2]) - mesh.position(i[0])));
    if (!(i[0] != i[1] && i[1] != i[2] && i[0] != i[2] && area > 0)) continue;
    kept.insert(kept.end(), i, i + 3);
    if (!mesh.triangle_materials.empty()) kept_materials.push_back(mesh.triangle_materials[t]);
  }
  const std::size_t removed = mesh.triangle_count() - kept.size() / 3;
  mesh.indices.swap(kept);
  mesh.triangle_materials.swap(kept_materials);
  return removed;
}

void check_manifold(const TriangleMesh& mesh, const std::string& source) {
  std::size_t bad = 0;
  Edge first{};
  for (const auto& [edge, triangles] : edge_triangles(mesh))
    if (triangles.size() > 2) {
      if (bad++ == 0) first = edge;
    }
  if (bad > 0)
    throw Error(fmt::format(
        "{}: {} non-manifold edges (more than two triangles share them; the first joins "
        "({:g}, {:g}, {:g}) and ({:g}, {:g}, {:g})): --charts auto needs a manifold mesh; repair "
        "it, or give it uvs and use --charts keep",
        source, bad, mesh.position(first.first).x, mesh.position(first.first).y, mesh.position(first.first).z,
        mesh.position(first.second).x, mesh.position(first.second).y, mesh.position(first.second).z));
}

}  // namespace brt
