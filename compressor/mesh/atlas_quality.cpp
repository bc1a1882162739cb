#include "compressor/mesh/atlas_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "compressor/mesh/mesh_topology.h"

namespace brt {
namespace {

// Union-find over triangles joined by split-mesh edges.
struct Components {
  std::vector<std::uint32_t> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

double signed_uv_area(const TriangleMesh& m, std::size_t t) {
  const std::uint32_t* i = &m.indices[3 * t];
  const float* a = &m.uvs[2 * i[0]];
  const float* b = &m.uvs[2 * i[1]];
  const float* c = &m.uvs[2 * i[2]];
  return 0.5 * ((double(b[0]) - a[0]) * (double(c[1]) - a[1]) - (double(b[1]) - a[1]) * (double(c[0]) - a[0]));
}

// Singular values (largest first) of the linear map from the triangle (in its plane) to uv.
std::pair<double, double> singular_values(const TriangleMesh& m, std::size_t t) {
  const std::uint32_t* i = &m.indices[3 * t];
  const Vec3 e1 = m.position(i[1]) - m.position(i[0]), e2 = m.position(i[2]) - m.position(i[0]);
  const double x1 = length(e1), x2 = dot(e2, e1) / x1, y2 = length(e2 - (x2 / x1) * e1);
  const double du1 = double(m.uvs[2 * i[1]]) - m.uvs[2 * i[0]], dv1 = double(m.uvs[2 * i[1] + 1]) - m.uvs[2 * i[0] + 1];
  const double du2 = double(m.uvs[2 * i[2]]) - m.uvs[2 * i[0]], dv2 = double(m.uvs[2 * i[2] + 1]) - m.uvs[2 * i[0] + 1];
  // J maps (x, y) to (u, v): columns J e_x = d1 / x1, J e_y = (d2 - x2 * J e_x) / y2.
  const double a = du1 / x1, c = dv1 / x1, b = (du2 - x2 * a) / y2, d = (dv2 - x2 * c) / y2;
  const double f = a * a + b * b + c * c + d * d, det = std::fabs(a * d - b * c);
  const double root = std::sqrt(std::max(0.0, 0.25 * f * f - det * det));
  const double s1 = std::sqrt(0.5 * f + root), s2 = std::sqrt(std::max(0.0, 0.5 * f - root));
  return {s1, s2};
}

// Area-weighted percentile p of (value, area) pairs.
double percentile(std::vector<std::pair<double, double>> values, double p) {
  std::sort(values.begin(), values.end());
  double total = 0, acc = 0;
  for (const auto& [v, a] : values) total += a;
  for (const auto& [v, a] : values) {
    acc += a;
    if (acc >= p * total) return v;
  }
  return values.empty() ? 0 : values.back().first;
}

}  // namespace

AtlasQuality measure_atlas(const TriangleMesh& m, const std::vector<std::uint32_t>& welded_of) {
  AtlasQuality q;
  const std::size_t n = m.triangle_count();
  Components components(n);
  for (const auto& [edge, triangles] : edge_triangles(m))
    for (std::size_t k = 1; k < triangles.size(); ++k) components.join(triangles[0], triangles[k]);
  // Seams: edges of the welded surface whose two triangles do not share the split edge.
  const TriangleMesh welded = welded_surface(m, welded_of);
  const auto split_edges = edge_triangles(m);
  double total = 0, seams = 0;
  for (const auto& [edge, triangles] : edge_triangles(welded)) {
    const double len = length(welded.position(edge.first) - welded.position(edge.second));
    total += len;
    if (triangles.size() != 2) continue;
    // Seam: the two triangles reach this edge through different split vertices.
    const std::uint32_t* i = &m.indices[3 * triangles[0]];
    for (int k = 0; k < 3; ++k)
      if (edge_of(welded_of[i[k]], welded_of[i[(k + 1) % 3]]) == edge &&
          split_edges.at(edge_of(i[k], i[(k + 1) % 3])).size() < 2)
        seams += len;
  }
  q.seam_fraction = total > 0 ? seams / total : 0;
  // Orientation per chart by its signed uv area; stretch per triangle.
  std::map<std::uint32_t, double> chart_area;
  for (std::size_t t = 0; t < n; ++t)
    chart_area[components.find(static_cast<std::uint32_t>(t))] += signed_uv_area(m, t);
  q.charts = chart_area.size();
  std::vector<std::pair<double, double>> stretch_area, scale_area;  // (value, surface area)
  double area3d = 0, area_uv = 0, stretch_sum = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const double a = signed_uv_area(m, t),
                 sign = chart_area[components.find(static_cast<std::uint32_t>(t))] >= 0 ? 1 : -1;
    if (!(a * sign > 0)) ++q.flipped;
    const std::uint32_t* i = &m.indices[3 * t];
    const double area = 0.5 * length(cross(m.position(i[1]) - m.position(i[0]), m.position(i[2]) - m.position(i[0])));
    const auto [s1, s2] = singular_values(m, t);
    const double stretch = s2 > 0 ? s1 / s2 : std::numeric_limits<double>::infinity();
    area3d += area;
    area_uv += std::fabs(a);
    if (std::isfinite(stretch)) stretch_sum += stretch * area;
    stretch_area.emplace_back(stretch, area);
    scale_area.emplace_back(std::sqrt(s1 * s2), area);
  }
  q.stretch_mean = area3d > 0 ? stretch_sum / area3d : 0;
  q.stretch_p95 = percentile(stretch_area, 0.95);
  q.scale_p05 = percentile(scale_area, 0.05);
  q.scale_p95 = percentile(scale_area, 0.95);
  q.uv_per_world = area3d > 0 ? std::sqrt(area_uv / area3d) : 0;
  return q;
}

}  // namespace brt
