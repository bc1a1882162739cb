#include "core/geometry/displacement.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace brt {

double sample_height(const Image& height, double u, double v) {
  // The tile convention (core/meso/tile_coordinates.h): row 0, the image's top, at v near 0,
  // as a meso height tile reads the same file.
  const double x = u * height.width - 0.5, y = v * height.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto texel = [&](double ix, double iy) {
    const int px = static_cast<int>(((static_cast<long long>(ix) % height.width) + height.width) % height.width);
    const int py = static_cast<int>(((static_cast<long long>(iy) % height.height) + height.height) % height.height);
    return luminance(height.at(px, py));
  };
  return (1 - ty) * ((1 - tx) * texel(fx, fy) + tx * texel(fx + 1, fy)) +
         ty * ((1 - tx) * texel(fx, fy + 1) + tx * texel(fx + 1, fy + 1));
}

namespace {

// A point of a subdivided triangle, as integer barycentric weights out of n. Summing
// the corners in ascending vertex-index order with exact weights k/n makes the points a
// shared edge produces identical in both of its triangles, so the displaced surface has
// no cracks where the uvs are continuous.
template <int N>
void blend(const std::vector<float>& data, const std::uint32_t* corner, const int* weight, int n, float* out) {
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return corner[a] < corner[b]; });
  for (int c = 0; c < N; ++c) {
    double sum = 0;
    for (int k : order)
      if (weight[k] != 0) sum += static_cast<double>(weight[k]) / n * data[N * corner[k] + c];
    out[c] = static_cast<float>(sum);
  }
}

}  // namespace

TriangleMesh displace(const TriangleMesh& mesh, const Image& height, double scale, int subdivisions,
                      const std::string& source) {
  if (mesh.uvs.empty()) throw Error(source + ": displacement needs a mesh with uvs");
  if (subdivisions < 1) throw Error(source + ": displacement.subdivisions must be at least 1");
  const int n = subdivisions;
  TriangleMesh smooth;  // displacement follows smooth normals even on a flat-shaded mesh
  if (mesh.normals.empty()) {
    smooth = mesh;
    compute_vertex_normals(smooth);
  }
  const TriangleMesh& in = mesh.normals.empty() ? smooth : mesh;
  TriangleMesh out;
  out.material_names = mesh.material_names;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::uint32_t* corner = &mesh.indices[3 * t];
    const auto base = static_cast<std::uint32_t>(out.vertex_count());
    // Vertices (i, j) with i + j <= n, row by row.
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        const int weight[3] = {n - i - j, i, j};
        float p[3], nrm[3], uv[2];
        blend<3>(mesh.positions, corner, weight, n, p);
        blend<3>(in.normals, corner, weight, n, nrm);
        blend<2>(mesh.uvs, corner, weight, n, uv);
        const Vec3 dir = normalized(Vec3{nrm[0], nrm[1], nrm[2]});
        const double h = scale * sample_height(height, uv[0], uv[1]);
        out.positions.insert(out.positions.end(),
                             {static_cast<float>(p[0] + h * dir.x), static_cast<float>(p[1] + h * dir.y),
                              static_cast<float>(p[2] + h * dir.z)});
        out.uvs.insert(out.uvs.end(), {uv[0], uv[1]});
      }
    auto index = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * (n + 1) - i * (i - 1) / 2 + j); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - i; ++j) {
        out.indices.insert(out.indices.end(), {index(i, j), index(i + 1, j), index(i, j + 1)});
        if (j + 1 < n - i)
          out.indices.insert(out.indices.end(), {index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      }
    if (!mesh.triangle_materials.empty())
      out.triangle_materials.insert(out.triangle_materials.end(), static_cast<std::size_t>(n) * n,
                                    mesh.triangle_materials[t]);
  }
  compute_vertex_normals(out);
  return out;
}

}  // namespace brt
