#include "core/geometry/triangle_mesh.h"

#include <cmath>

#include "core/util/error.h"

namespace brt {

Bounds bounds_of(const TriangleMesh& mesh) {
  Bounds b;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 p = mesh.position(v);
    b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
    b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
  }
  return b;
}

TriangleMesh submesh(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles) {
  TriangleMesh part;
  constexpr std::uint32_t kUnused = 0xffffffffu;
  std::vector<std::uint32_t> renumbered(mesh.vertex_count(), kUnused);
  for (const std::uint32_t t : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.indices[3 * std::size_t(t) + k];
      if (renumbered[v] == kUnused) {
        renumbered[v] = static_cast<std::uint32_t>(part.vertex_count());
        part.positions.insert(part.positions.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
        if (!mesh.normals.empty())
          part.normals.insert(part.normals.end(), &mesh.normals[3 * v], &mesh.normals[3 * v] + 3);
        if (!mesh.uvs.empty()) part.uvs.insert(part.uvs.end(), &mesh.uvs[2 * v], &mesh.uvs[2 * v] + 2);
      }
      part.indices.push_back(renumbered[v]);
    }
  return part;
}

void compute_vertex_normals(TriangleMesh& mesh) {
  std::vector<Vec3> sum(mesh.vertex_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* i = &mesh.indices[3 * t];
    // The cross product's length is twice the area: area weighting for free.
    const Vec3 n = cross(mesh.position(i[1]) - mesh.position(i[0]), mesh.position(i[2]) - mesh.position(i[0]));
    for (int k = 0; k < 3; ++k) sum[i[k]] = sum[i[k]] + n;
  }
  mesh.normals.assign(3 * mesh.vertex_count(), 0.0f);
  for (std::size_t v = 0; v < sum.size(); ++v) {
    const double len = length(sum[v]);
    const Vec3 n = len > 0 ? (1.0 / len) * sum[v] : Vec3{0, 1, 0};
    mesh.normals[3 * v] = static_cast<float>(n.x);
    mesh.normals[3 * v + 1] = static_cast<float>(n.y);
    mesh.normals[3 * v + 2] = static_cast<float>(n.z);
  }
}

std::vector<float> compute_tangents(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertex_count();
  std::vector<Vec3> tu(nv), tv(nv);
  if (!mesh.uvs.empty()) {
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      const std::uint32_t* i = &mesh.indices[3 * t];
      const Vec3 e1 = mesh.position(i[1]) - mesh.position(i[0]), e2 = mesh.position(i[2]) - mesh.position(i[0]);
      const double du1 = mesh.uvs[2 * i[1]] - mesh.uvs[2 * i[0]], dv1 = mesh.uvs[2 * i[1] + 1] - mesh.uvs[2 * i[0] + 1];
      const double du2 = mesh.uvs[2 * i[2]] - mesh.uvs[2 * i[0]], dv2 = mesh.uvs[2 * i[2] + 1] - mesh.uvs[2 * i[0] + 1];
      const double det = du1 * dv2 - du2 * dv1;
      if (std::fabs(det) < 1e-20) continue;  // degenerate uv triangle: no information
      const Vec3 dpdu = (1.0 / det) * (dv2 * e1 - dv1 * e2), dpdv = (1.0 / det) * (du1 * e2 - du2 * e1);
      for (int k = 0; k < 3; ++k) {
        tu[i[k]] = tu[i[k]] + dpdu;
        tv[i[k]] = tv[i[k]] + dpdv;
      }
    }
  }
  std::vector<float> out(4 * nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 n = mesh.normal(v);
    Vec3 t = tu[v] - dot(tu[v], n) * n;  // Gram-Schmidt against the normal
    const bool usable = length(t) > 1e-12;
    t = usable ? normalized(t) : any_perpendicular(n);
    const double sign = usable && dot(cross(n, t), tv[v]) < 0 ? -1.0 : 1.0;
    out[4 * v] = static_cast<float>(t.x);
    out[4 * v + 1] = static_cast<float>(t.y);
    out[4 * v + 2] = static_cast<float>(t.z);
    out[4 * v + 3] = static_cast<float>(sign);
  }
  return out;
}

void check_mesh(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.triangle_count() == 0) throw Error(source + ": mesh has no triangles");
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.vertex_count())
      throw Error(source + ": triangle " + std::to_string(i / 3) + " refers to vertex " +
                  std::to_string(mesh.indices[i]) + " of " + std::to_string(mesh.vertex_count()));
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    throw Error(source + ": normal count differs from vertex count");
  if (!mesh.uvs.empty() && mesh.uvs.size() != 2 * mesh.vertex_count())
    throw Error(source + ": uv count differs from vertex count");
  auto check_finite = [&](const std::vector<float>& values, std::size_t per_vertex, const char* what) {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        throw Error(source + ": vertex " + std::to_string(i / per_vertex) + ": its " + what + " is not finite");
  };
  check_finite(mesh.positions, 3, "position");
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    if (std::fabs(mesh.positions[i]) > kMaxCoordinate)
      throw Error(source + ": vertex " + std::to_string(i / 3) + ": a coordinate of " +
                  std::to_string(mesh.positions[i]) + " lies beyond +-1e15");
  check_finite(mesh.normals, 3, "normal");
  check_finite(mesh.uvs, 2, "uv");
}

}  // namespace brt
