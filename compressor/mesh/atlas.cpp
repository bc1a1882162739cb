#include "compressor/mesh/atlas.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>

#include "compressor/mesh/mesh_topology.h"
#include "core/math/constants.h"

namespace brt {
namespace {

Vec3 face_normal(const TriangleMesh& m, std::uint32_t t) {
  const std::uint32_t* i = &m.indices[3 * t];
  return cross(m.position(i[1]) - m.position(i[0]), m.position(i[2]) - m.position(i[0]));
}

// Triangles that share an edge with t (manifold: at most one per edge).
using Neighbours = std::vector<std::array<std::int64_t, 3>>;

Neighbours neighbours_of(const TriangleMesh& m) {
  Neighbours n(m.triangle_count(), {-1, -1, -1});
  for (const auto& [edge, triangles] : edge_triangles(m)) {
    if (triangles.size() != 2) continue;
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t t = triangles[side];
      for (int k = 0; k < 3; ++k)
        if (edge_of(m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]) == edge) n[t][k] = triangles[1 - side];
    }
  }
  return n;
}

// Region growing over `pool` (triangle ids): breadth first from the lowest unassigned
// triangle, taking neighbours within `max_angle` of the chart's area-weighted normal.
std::vector<std::vector<std::uint32_t>> grow_charts(const TriangleMesh& m, const Neighbours& nb,
                                                    const std::vector<std::uint32_t>& pool, double max_angle) {
  std::map<std::uint32_t, bool> open;  // in the pool and not yet in a chart
  for (std::uint32_t t : pool) open[t] = true;
  const double cos_max = std::cos(max_angle);
  std::vector<std::vector<std::uint32_t>> charts;
  for (std::uint32_t seed : pool) {
    if (!open[seed]) continue;
    open[seed] = false;
    std::vector<std::uint32_t> chart = {seed};
    Vec3 sum = face_normal(m, seed);
    std::deque<std::uint32_t> queue = {seed};
    while (!queue.empty()) {
      const std::uint32_t t = queue.front();
      queue.pop_front();
      for (std::int64_t n : nb[t]) {
        if (n < 0) continue;
        auto it = open.find(static_cast<std::uint32_t>(n));
        if (it == open.end() || !it->second) continue;
        const Vec3 fn = face_normal(m, it->first);
        if (dot(normalized(fn), normalized(sum)) < cos_max) continue;
        it->second = false;
        sum = sum + fn;
        chart.push_back(it->first);
        queue.push_back(it->first);
      }
    }
    charts.push_back(std::move(chart));
  }
  return charts;
}

// A triangle in its own plane: p0 = (0, 0), p1 = (x1, 0), p2 = (x2, y2), counter-clockwise.
struct LocalTriangle {
  double x1, x2, y2;
  double area() const { return 0.5 * x1 * y2; }
};

LocalTriangle local_of(Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double l1 = length(e1), x2 = dot(e2, e1) / l1;
  return {l1, x2, length(e2 - (x2 / l1) * e1)};
}

// Gradients of the three barycentric hat functions in the local frame.
void hat_gradients(const LocalTriangle& t, double gx[3], double gy[3]) {
  const double a2 = t.x1 * t.y2;  // twice the area
  const double px[3] = {0, t.x1, t.x2}, py[3] = {0, 0, t.y2};
  for (int k = 0; k < 3; ++k) {  // R90 of the opposite edge (p[k+2] - p[k+1]), over twice the area
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    gx[k] = -(py[j] - py[i]) / a2;
    gy[k] = (px[j] - px[i]) / a2;
  }
}

double signed_uv_area(const TriangleMesh& m, std::uint32_t t, const std::vector<double>& uv) {
  const std::uint32_t* i = &m.indices[3 * t];
  const double* a = &uv[2 * i[0]];
  const double* b = &uv[2 * i[1]];
  const double* c = &uv[2 * i[2]];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

// Charts flattened recursively: a chart whose map flips a triangle is grown again with
// half the angle; single triangles always flatten.
void flatten(const TriangleMesh& m, const Neighbours& nb, const std::vector<std::uint32_t>& pool, double angle,
             std::vector<std::vector<std::uint32_t>>& charts, std::vector<double>& uv) {
  for (std::vector<std::uint32_t>& chart : grow_charts(m, nb, pool, angle)) {
    if (lscm(m, chart, uv) || chart.size() == 1)
      charts.push_back(std::move(chart));
    else
      flatten(m, nb, chart, 0.5 * angle, charts, uv);
  }
}

}  // namespace

bool lscm(const TriangleMesh& m, const std::vector<std::uint32_t>& triangles, std::vector<double>& uv) {
  std::map<std::uint32_t, int> local;  // mesh vertex -> unknown index
  for (std::uint32_t t : triangles)
    for (int k = 0; k < 3; ++k) local.try_emplace(m.indices[3 * t + k], static_cast<int>(local.size()));
  std::vector<std::uint32_t> vertex(local.size());
  for (const auto& [v, i] : local) vertex[i] = v;
  // Pins: a vertex far from the first, and the vertex farthest from it.
  auto farthest = [&](std::uint32_t from) {
    std::uint32_t best = from;
    for (std::uint32_t v : vertex)
      if (length(m.position(v) - m.position(from)) > length(m.position(best) - m.position(from))) best = v;
    return best;
  };
  const std::uint32_t pin_a = farthest(vertex[0]), pin_b = farthest(pin_a);
  const double pinned[2][2] = {{0, 0}, {length(m.position(pin_b) - m.position(pin_a)), 0}};
  // Unknowns u_0, v_0, u_1, v_1, ... of the free vertices; the pinned ones move to the right side.
  const int n = static_cast<int>(vertex.size());
  std::vector<int> column(n, -1);
  int free_count = 0;
  for (int i = 0; i < n; ++i)
    if (vertex[i] != pin_a && vertex[i] != pin_b) column[i] = free_count++;
  double area3d = 0;
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> rhs;
  for (std::uint32_t t : triangles) {
    const std::uint32_t* i = &m.indices[3 * t];
    const LocalTriangle lt = local_of(m.position(i[0]), m.position(i[1]), m.position(i[2]));
    area3d += lt.area();
    double gx[3], gy[3];
    hat_gradients(lt, gx, gy);
    const double w = std::sqrt(lt.area());
    // Cauchy–Riemann residuals u_x - v_y and u_y + v_x, weighted by sqrt(area).
    for (int row = 0; row < 2; ++row) {
      const int r = static_cast<int>(rhs.size());
      double b = 0;
      for (int k = 0; k < 3; ++k) {
        const double cu = w * (row == 0 ? gx[k] : gy[k]), cv = w * (row == 0 ? -gy[k] : gx[k]);
        const int li = local[i[k]];
        if (column[li] >= 0) {
          entries.emplace_back(r, 2 * column[li], cu);
          entries.emplace_back(r, 2 * column[li] + 1, cv);
        } else {
          const double* p = pinned[i[k] == pin_a ? 0 : 1];
          b -= cu * p[0] + cv * p[1];
        }
      }
      rhs.push_back(b);
    }
  }
  std::vector<double> solution(2 * free_count, 0.0);
  if (free_count > 0) {
    Eigen::SparseMatrix<double> a(static_cast<int>(rhs.size()), 2 * free_count);
    a.setFromTriplets(entries.begin(), entries.end());
    const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
    const Eigen::SparseMatrix<double> normal = a.transpose() * a;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
    if (solver.info() != Eigen::Success) return false;
    const Eigen::VectorXd x = solver.solve(a.transpose() * b);
    if (solver.info() != Eigen::Success) return false;
    for (int k = 0; k < 2 * free_count; ++k) solution[k] = x[k];
  }
  for (int i = 0; i < n; ++i) {
    const double* p = column[i] >= 0 ? &solution[2 * column[i]] : pinned[vertex[i] == pin_a ? 0 : 1];
    uv[2 * vertex[i]] = p[0];
    uv[2 * vertex[i] + 1] = p[1];
  }
  // World scale: uv area = surface area.
  double area_uv = 0;
  bool flipped = false;
  for (std::uint32_t t : triangles) {
    const double a = signed_uv_area(m, t, uv);
    area_uv += a;
    flipped = flipped || !(a > 0);
  }
  if (!(area_uv > 0)) return false;
  const double s = std::sqrt(area3d / area_uv);
  const double* origin = &uv[2 * pin_a];
  const double ox = origin[0], oz = origin[1];
  for (std::uint32_t v : vertex) {
    uv[2 * v] = s * (uv[2 * v] - ox);
    uv[2 * v + 1] = s * (uv[2 * v + 1] - oz);
  }
  return !flipped;
}

Atlas build_atlas(const TriangleMesh& welded, double max_chart_angle_degrees) {
  const Neighbours nb = neighbours_of(welded);
  std::vector<std::uint32_t> all(welded.triangle_count());
  for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
  std::vector<double> uv(2 * welded.vertex_count(), 0.0);
  Atlas atlas;
  atlas.chart.assign(welded.triangle_count(), 0);
  std::map<std::pair<std::uint32_t, std::size_t>, std::uint32_t> split;  // (vertex, chart) -> output vertex
  std::vector<std::vector<std::uint32_t>> found;
  flatten(welded, nb, all, max_chart_angle_degrees / kDegrees, found, uv);
  // uv holds one value per input vertex, so a seam vertex has the uv of the last chart
  // flattened: flatten each chart again and copy its uvs out before the next one.
  for (std::size_t c = 0; c < found.size(); ++c) {
    lscm(welded, found[c], uv);
    for (std::uint32_t t : found[c]) {
      atlas.chart[t] = static_cast<std::uint32_t>(c);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = welded.indices[3 * t + k];
        auto [it, added] = split.try_emplace({v, c}, static_cast<std::uint32_t>(atlas.mesh.vertex_count()));
        if (added) {
          atlas.mesh.positions.insert(atlas.mesh.positions.end(), &welded.positions[3 * v],
                                      &welded.positions[3 * v + 3]);
          atlas.mesh.normals.insert(atlas.mesh.normals.end(), &welded.normals[3 * v], &welded.normals[3 * v + 3]);
          atlas.mesh.uvs.insert(atlas.mesh.uvs.end(),
                                {static_cast<float>(uv[2 * v]), static_cast<float>(uv[2 * v + 1])});
          atlas.welded_of.push_back(v);
        }
      }
    }
  }
  // Triangles in their input order, with the split vertices.
  for (std::uint32_t t = 0; t < welded.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) atlas.mesh.indices.push_back(split.at({welded.indices[3 * t + k], atlas.chart[t]}));
  atlas.mesh.triangle_materials = welded.triangle_materials;
  atlas.mesh.material_names = welded.material_names;
  atlas.charts = found.size();
  return atlas;
}

}  // namespace brt
