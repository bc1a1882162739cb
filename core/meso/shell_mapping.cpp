#include "core/meso/shell_mapping.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/util/error.h"
#include "core/util/memory_budget.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

constexpr std::uint64_t kNoEdge = std::numeric_limits<std::uint64_t>::max();

// A point of a clipped tile polygon: tile coordinates (x, z) (in the global tile plane,
// copy offset included), height y and the tile's shading normal there.
struct Point {
  double x = 0, y = 0, z = 0;
  Vec3 n;
  int edge = -1;    // lies on macro edge 0..2 of the triangle being clipped
  int corner = -1;  // is macro corner 0..2
};

Point lerp(const Point& a, const Point& b, double s) {
  Point p;
  p.x = a.x + s * (b.x - a.x);
  p.y = a.y + s * (b.y - a.y);
  p.z = a.z + s * (b.z - a.z);
  p.n = a.n + s * (b.n - a.n);
  return p;
}

bool lex_less(const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.z < b.z); }

// The line a polygon edge lies on, by two endpoints in canonical order: every
// intersection with it is computed from these, never from the polygon's own (already
// clipped) vertices, so the same edge gives the same points in every triangle.
struct Carrier {
  Point a, b;
  int macro_edge = -1;   // the edge runs along this macro edge
  bool pending = false;  // clip(): runs along the clip line, endpoints not known yet
};

Carrier carrier(const Point& p, const Point& q, int macro_edge = -1) {
  return lex_less(q, p) ? Carrier{q, p, macro_edge, false} : Carrier{p, q, macro_edge, false};
}

struct Polygon {
  std::vector<Point> points;
  std::vector<Carrier> edges;  // edges[i] runs from points[i] to points[i + 1]
  Point triangle[3];           // the tile triangle it was cut from

  // Height and normal of the tile triangle above (x, z); false for a vertical triangle.
  bool on_triangle(Point& p) const {
    const Point &a = triangle[0], &b = triangle[1], &c = triangle[2];
    const double det = (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
    const double scale = std::fabs(b.x - a.x) + std::fabs(c.x - a.x) + std::fabs(b.z - a.z) + std::fabs(c.z - a.z);
    if (!(std::fabs(det) > 1e-9 * scale * scale)) return false;
    const double w1 = ((p.x - a.x) * (c.z - a.z) - (p.z - a.z) * (c.x - a.x)) / det;
    const double w2 = ((b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x)) / det;
    p.y = (1 - w1 - w2) * a.y + w1 * b.y + w2 * c.y;
    p.n = (1 - w1 - w2) * a.n + w1 * b.n + w2 * c.n;
    return true;
  }
};

// A clip line x = value (axis 0) or z = value (axis 2), keeping the side `sign` * (c - value) >= 0.
struct AxisLine {
  int axis;
  double value, sign;
  double side(const Point& p) const { return sign * ((axis == 0 ? p.x : p.z) - value); }
  void tag(Point&, const Polygon&) const {}
  Point cut(const Carrier& c) const {
    const double ca = axis == 0 ? c.a.x : c.a.z, cb = axis == 0 ? c.b.x : c.b.z;
    Point p = lerp(c.a, c.b, (value - ca) / (cb - ca));
    (axis == 0 ? p.x : p.z) = value;
    return p;
  }
};

struct Corner {
  Point uv;  // tile coordinates (x, z)
  Vec3 position, normal;
  std::uint32_t vertex;
};

// A macro edge as a clip line: endpoints in canonical order, and the sign that makes the
// triangle's interior positive.
struct EdgeLine {
  Point a, b;  // a < b lexicographically
  double sign;
  int index;  // 0..2: edge (corner index, corner index + 1)
  double side(const Point& p) const {
    if (p.edge == index || (p.corner >= 0 && (p.corner == index || p.corner == (index + 1) % 3))) return 0;
    const double d = (b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x);
    // Within 1e-10 tile units of the line counts as on it (and is then mapped along the
    // edge): otherwise the two triangles of the edge would cut a vertex's two different
    // edges at two points a rounding error apart.
    if (std::fabs(d) <= 1e-10 * (std::fabs(b.x - a.x) + std::fabs(b.z - a.z))) return 0;
    return sign * d;
  }
  const Corner* corners;  // the triangle's three corners

  // A point exactly on the edge is mapped along the edge, as its neighbour maps it; one on
  // two edges (a macro edge along a cell line) is their shared corner.
  void tag(Point& p, const Polygon& polygon) const {
    if (p.corner >= 0 || p.edge == index) return;
    if (p.edge < 0) {
      p.edge = index;
      return;
    }
    const int corner = p.edge == (index + 1) % 3 ? p.edge : index;
    p.x = corners[corner].uv.x, p.z = corners[corner].uv.z;
    p.corner = corner, p.edge = -1;
    polygon.on_triangle(p);
  }
};

// Sutherland–Hodgman against one line, carrying edge carriers. `cut` makes the crossing
// point of a carrier; `along` is the carrier of new edges running along the line.
template <typename Line, typename Cut>
Polygon clip(const Polygon& in, const Line& line, Cut cut, int along_edge) {
  Polygon out;
  std::copy(in.triangle, in.triangle + 3, out.triangle);
  const std::size_t n = in.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& cur = in.points[i];
    const Point& next = in.points[(i + 1) % n];
    const double dc = line.side(cur), dn = line.side(next);
    if (dc >= 0) {
      out.points.push_back(cur);
      if (dc == 0) line.tag(out.points.back(), in);
      if (dn >= 0) {
        out.edges.push_back(in.edges[i]);
      } else if (dc == 0) {
        out.edges.push_back(Carrier{{}, {}, -1, true});
      } else {
        out.edges.push_back(in.edges[i]);
        out.points.push_back(cut(in.edges[i]));
        out.edges.push_back(Carrier{{}, {}, -1, true});
      }
    } else if (dn > 0) {
      out.points.push_back(cut(in.edges[i]));
      out.edges.push_back(in.edges[i]);
    }
  }
  // Edges along the line join consecutive points of the output.
  for (std::size_t i = 0; i < out.points.size(); ++i)
    if (out.edges[i].pending)
      out.edges[i] = carrier(out.points[i], out.points[(i + 1) % out.points.size()], along_edge);
  if (out.points.size() < 3) out.points.clear(), out.edges.clear();
  return out;
}

// The tile's triangles clipped to the cell [0, 1]^2 once, binned by their x-z bounds.
class ClippedTile {
 public:
  explicit ClippedTile(const TriangleMesh& tile) {
    for (std::size_t t = 0; t < tile.triangle_count(); ++t) {
      Polygon p;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = tile.indices[3 * t + k];
        Point q;
        q.x = tile.positions[3 * v];
        q.y = tile.positions[3 * v + 1];
        q.z = tile.positions[3 * v + 2];
        q.n = tile.normals.empty() ? Vec3{} : tile.normal(v);
        p.points.push_back(q);
      }
      if (tile.normals.empty()) {  // flat: the face normal
        const Vec3 a{p.points[0].x, p.points[0].y, p.points[0].z}, b{p.points[1].x, p.points[1].y, p.points[1].z},
            c{p.points[2].x, p.points[2].y, p.points[2].z};
        const Vec3 n = cross(b - a, c - a);
        if (!(length(n) > 0)) continue;
        for (Point& q : p.points) q.n = normalized(n);
      }
      for (int k = 0; k < 3; ++k) p.edges.push_back(carrier(p.points[k], p.points[(k + 1) % 3]));
      for (int k = 0; k < 3; ++k) p.triangle[k] = p.points[k];
      for (const AxisLine line : {AxisLine{0, 0, 1}, AxisLine{0, 1, -1}, AxisLine{2, 0, 1}, AxisLine{2, 1, -1}}) {
        p = clip(
            p, line, [&](const Carrier& c) { return line.cut(c); }, -1);
        if (p.points.empty()) break;
      }
      if (!p.points.empty()) polygons_.push_back(std::move(p));
    }
    grid_ = std::clamp(static_cast<int>(std::sqrt(polygons_.size() / 8.0)), 1, 256);
    bins_.resize(static_cast<std::size_t>(grid_) * grid_);
    for (std::uint32_t i = 0; i < polygons_.size(); ++i) {
      double lo[2] = {1, 1}, hi[2] = {0, 0};
      for (const Point& q : polygons_[i].points) {
        lo[0] = std::min(lo[0], q.x), hi[0] = std::max(hi[0], q.x);
        lo[1] = std::min(lo[1], q.z), hi[1] = std::max(hi[1], q.z);
      }
      for (int j = bin(lo[1]); j <= bin(hi[1]); ++j)
        for (int k = bin(lo[0]); k <= bin(hi[0]); ++k) bins_[static_cast<std::size_t>(j) * grid_ + k].push_back(i);
    }
  }

  std::size_t size() const { return polygons_.size(); }
  const Polygon& polygon(std::uint32_t i) const { return polygons_[i]; }

  // Calls f(polygon index) once for each polygon whose bins overlap [x0, x1] x [z0, z1].
  template <typename F>
  void for_each_in(double x0, double x1, double z0, double z1, std::vector<std::uint32_t>& stamp, std::uint32_t query,
                   F f) const {
    for (int j = bin(z0); j <= bin(z1); ++j)
      for (int k = bin(x0); k <= bin(x1); ++k)
        for (std::uint32_t i : bins_[static_cast<std::size_t>(j) * grid_ + k]) {
          if (stamp[i] == query) continue;
          stamp[i] = query;
          f(i);
        }
  }

 private:
  int bin(double c) const { return std::clamp(static_cast<int>(std::floor(c * grid_)), 0, grid_ - 1); }
  std::vector<Polygon> polygons_;
  int grid_ = 1;
  std::vector<std::vector<std::uint32_t>> bins_;
};

// One macro triangle's share of the output.
struct Piece {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> indices;  // local to the piece
  std::vector<std::uint64_t> vertex_edge;
  std::size_t copies = 0;
};

class TriangleMapper {
 public:
  TriangleMapper(const std::array<Corner, 3>& c, double area_sign, const ShellMappingOptions& o) : c_(c), o_(o) {
    for (int e = 0; e < 3; ++e) {
      const Point& p = c_[e].uv;
      const Point& q = c_[(e + 1) % 3].uv;
      // Interior positive: for a counter-clockwise footprint, left of (p -> q).
      const bool swapped = lex_less(q, p);
      lines_[e] = EdgeLine{swapped ? q : p, swapped ? p : q, area_sign * (swapped ? -1.0 : 1.0), e, c_.data()};
    }
    // Tile-coordinate Jacobian of the macro triangle: dP/ds and dP/dt (world per tile unit).
    const Vec3 e1 = c_[1].position - c_[0].position, e2 = c_[2].position - c_[0].position;
    const double s1 = c_[1].uv.x - c_[0].uv.x, t1 = c_[1].uv.z - c_[0].uv.z;
    const double s2 = c_[2].uv.x - c_[0].uv.x, t2 = c_[2].uv.z - c_[0].uv.z;
    const double det = s1 * t2 - s2 * t1;
    dp_ds_ = (1.0 / det) * (t2 * e1 - t1 * e2);
    dp_dt_ = (1.0 / det) * (s1 * e2 - s2 * e1);
    inv_area_ = 1.0 / det;
  }

  void map(const Polygon& tile_polygon, double dx, double dz, Piece& out) const {
    // Most polygons lie wholly outside an edge (the footprint's bounding box is larger than
    // the footprint) or strictly inside all three; clipping would return them unchanged.
    bool inside = true;
    for (const EdgeLine& line : lines_) {
      bool any_in = false;
      for (Point q : tile_polygon.points) {
        q.x += dx, q.z += dz;
        const double d = line.side(q);
        any_in = any_in || d >= 0;
        inside = inside && d > 0;
      }
      if (!any_in) return;
    }
    Polygon p = tile_polygon;
    for (Point& q : p.points) q.x += dx, q.z += dz;
    for (Carrier& e : p.edges) e.a.x += dx, e.a.z += dz, e.b.x += dx, e.b.z += dz;
    for (Point& q : p.triangle) q.x += dx, q.z += dz;
    for (const EdgeLine& line : lines_) {
      if (inside) break;
      p = clip(
          p, line, [&](const Carrier& c) { return cut(c, line.index, p); }, line.index);
      if (p.points.empty()) return;
    }
    emit(p, out);
  }

 private:
  // Where carrier c crosses macro edge e.
  Point cut(const Carrier& c, int e, const Polygon& polygon) const {
    const EdgeLine& l = lines_[e];
    if (c.macro_edge >= 0) {  // two macro edges meet at their shared corner
      const int corner = c.macro_edge == (e + 1) % 3 ? c.macro_edge : e;
      Point p = c_[corner].uv;
      p.corner = corner;
      // On the tile triangle's plane: the same point for every macro triangle at the corner.
      if (polygon.on_triangle(p)) return p;
      const double len = std::hypot(c.b.x - c.a.x, c.b.z - c.a.z);
      const Point q = lerp(c.a, c.b, len > 0 ? std::hypot(p.x - c.a.x, p.z - c.a.z) / len : 0);
      p.y = q.y, p.n = q.n;
      return p;
    }
    const double ex = l.b.x - l.a.x, ez = l.b.z - l.a.z;
    const double denom = (c.b.x - c.a.x) * ez - (c.b.z - c.a.z) * ex;
    const double s = denom == 0 ? 0 : ((l.a.x - c.a.x) * ez - (l.a.z - c.a.z) * ex) / denom;
    Point p = lerp(c.a, c.b, std::clamp(s, 0.0, 1.0));
    p.edge = e;
    return p;
  }

  // Surface point and unit normal under tile point q.
  void surface(const Point& q, Vec3& position, Vec3& normal, std::uint64_t& edge_key) const {
    edge_key = kNoEdge;
    if (q.corner >= 0) {
      position = c_[q.corner].position, normal = c_[q.corner].normal;
      return;
    }
    if (q.edge >= 0) {  // along the edge, from its canonical first endpoint
      const Corner& p0 = c_[q.edge];
      const Corner& p1 = c_[(q.edge + 1) % 3];
      const bool swapped = lex_less(p1.uv, p0.uv);
      const Corner& a = swapped ? p1 : p0;
      const Corner& b = swapped ? p0 : p1;
      const double ex = b.uv.x - a.uv.x, ez = b.uv.z - a.uv.z;
      const double t = ((q.x - a.uv.x) * ex + (q.z - a.uv.z) * ez) / (ex * ex + ez * ez);
      position = a.position + t * (b.position - a.position);
      normal = a.normal + t * (b.normal - a.normal);
      const std::uint64_t lo = std::min(a.vertex, b.vertex), hi = std::max(a.vertex, b.vertex);
      edge_key = lo << 32 | hi;
      return;
    }
    const double b1 =
        ((q.x - c_[0].uv.x) * (c_[2].uv.z - c_[0].uv.z) - (q.z - c_[0].uv.z) * (c_[2].uv.x - c_[0].uv.x)) * inv_area_;
    const double b2 =
        ((c_[1].uv.x - c_[0].uv.x) * (q.z - c_[0].uv.z) - (c_[1].uv.z - c_[0].uv.z) * (q.x - c_[0].uv.x)) * inv_area_;
    const double b0 = 1 - b1 - b2;
    position = b0 * c_[0].position + b1 * c_[1].position + b2 * c_[2].position;
    normal = b0 * c_[0].normal + b1 * c_[1].normal + b2 * c_[2].normal;
  }

  void emit(const Polygon& p, Piece& out) const {
    const std::uint32_t base = static_cast<std::uint32_t>(out.positions.size() / 3);
    double det_sign = 1;
    for (const Point& q : p.points) {
      Vec3 position, normal;
      std::uint64_t key;
      surface(q, position, normal, key);
      const Vec3 n = length(normal) > 0 ? normalized(normal) : normalized(cross(dp_ds_, dp_dt_));
      const double h = o_.tile_size;
      const Vec3 world = position - ((o_.shell_top - q.y) * h) * n;
      // Tile normal to world: the inverse transpose of the map's Jacobian [dP/ds, h n, dP/dt].
      const Vec3 a = dp_ds_, b = h * n, c = dp_dt_;
      const double det = dot(a, cross(b, c));
      det_sign = det < 0 ? -1 : 1;
      const Vec3 nw = q.n.x * cross(b, c) + q.n.y * cross(c, a) + q.n.z * cross(a, b);
      const Vec3 shading = length(nw) > 0 ? normalized(det_sign * nw) : n;
      out.positions.insert(out.positions.end(),
                           {static_cast<float>(world.x), static_cast<float>(world.y), static_cast<float>(world.z)});
      out.normals.insert(out.normals.end(),
                         {static_cast<float>(shading.x), static_cast<float>(shading.y), static_cast<float>(shading.z)});
      if (o_.record_edges) out.vertex_edge.push_back(key);
    }
    // A mirroring map (det < 0) reverses the winding; restore it so the faces keep their side.
    for (std::uint32_t k = 1; k + 1 < p.points.size(); ++k) {
      if (det_sign > 0)
        out.indices.insert(out.indices.end(), {base, base + k, base + k + 1});
      else
        out.indices.insert(out.indices.end(), {base, base + k + 1, base + k});
    }
  }

  const std::array<Corner, 3>& c_;
  const ShellMappingOptions& o_;
  EdgeLine lines_[3];
  Vec3 dp_ds_, dp_dt_;
  double inv_area_ = 0;
};

Corner corner_of(const TriangleMesh& m, std::uint32_t v, double tile_size) {
  Corner c;
  c.uv.x = m.uvs[2 * v] / tile_size;
  c.uv.z = m.uvs[2 * v + 1] / tile_size;
  c.position = m.position(v);
  c.normal = m.normal(v);
  c.vertex = v;
  return c;
}

void check_inputs(const TriangleMesh& macro, const TriangleMesh& tile, const ShellMappingOptions& o) {
  if (!(o.tile_size > 0 && std::isfinite(o.tile_size)))
    throw Error(fmt::format("tile_size {:g}: expected a positive finite world length", o.tile_size));
  if (macro.uvs.empty()) throw Error("the macro mesh has no uvs: give it a parametrisation first (brt-compress mesh)");
  if (macro.normals.empty()) throw Error("the macro mesh has no normals");
  if (tile.triangle_count() == 0) throw Error("the tile has no triangles");
}

}  // namespace

ShellMapping map_tile_over_surface(const TriangleMesh& macro, const TriangleMesh& tile, const ShellMappingOptions& o) {
  check_inputs(macro, tile, o);
  const ClippedTile clipped(tile);
  // Estimated size first: the footprint area in tiles times the tile's polygons.
  double tiles_covered = 0;
  for (std::size_t t = 0; t < macro.triangle_count(); ++t) {
    const std::uint32_t* i = &macro.indices[3 * t];
    const Corner a = corner_of(macro, i[0], o.tile_size), b = corner_of(macro, i[1], o.tile_size),
                 c = corner_of(macro, i[2], o.tile_size);
    tiles_covered += 0.5 * std::fabs((b.uv.x - a.uv.x) * (c.uv.z - a.uv.z) - (b.uv.z - a.uv.z) * (c.uv.x - a.uv.x));
  }
  const double estimate = tiles_covered * static_cast<double>(clipped.size());
  if (estimate > static_cast<double>(o.max_triangles))
    throw Error(fmt::format(
        "tile_size {:g}: the object would be covered by {:.0f} tiles of {} triangles (~{:.3g} triangles, at most {} "
        "allowed): give a larger tile_size or a coarser tile (--voxel)",
        o.tile_size, tiles_covered, clipped.size(), estimate, o.max_triangles));
  // Positions, normals and indices of the mapped mesh, its pieces while they are made, and
  // Embree's copy and hierarchy: about 150 bytes a triangle.
  check_memory(estimate * 150, fmt::format("the ground truth's {:.3g} triangles", estimate));

  const std::size_t n = macro.triangle_count();
  std::vector<Piece> pieces(n);
  Progress progress("mapping tiles over the surface", n);
  std::vector<std::size_t> degenerate(n, 0);
  WorkerErrors errors;  // a bad_alloc in a worker reaches the caller as an error, not an abort
#pragma omp parallel
  {
    std::vector<std::uint32_t> stamp;
    std::uint32_t query = 0;
    errors.run(0, [&] { stamp.assign(clipped.size(), std::numeric_limits<std::uint32_t>::max()); });
#pragma omp for schedule(dynamic, 64)
    for (std::size_t t = 0; t < n; ++t)
      errors.run(t, [&] {
        const std::uint32_t* i = &macro.indices[3 * t];
        const std::array<Corner, 3> c = {corner_of(macro, i[0], o.tile_size), corner_of(macro, i[1], o.tile_size),
                                         corner_of(macro, i[2], o.tile_size)};
        const double area2 =
            (c[1].uv.x - c[0].uv.x) * (c[2].uv.z - c[0].uv.z) - (c[1].uv.z - c[0].uv.z) * (c[2].uv.x - c[0].uv.x);
        progress.advance();
        if (!(std::fabs(area2) > 0) || !std::isfinite(area2)) {
          degenerate[t] = 1;
          return;
        }
        const TriangleMapper mapper(c, area2 > 0 ? 1 : -1, o);
        double lo[2] = {c[0].uv.x, c[0].uv.z}, hi[2] = {c[0].uv.x, c[0].uv.z};
        for (const Corner& k : c) {
          lo[0] = std::min(lo[0], k.uv.x), hi[0] = std::max(hi[0], k.uv.x);
          lo[1] = std::min(lo[1], k.uv.z), hi[1] = std::max(hi[1], k.uv.z);
        }
        for (double cz = std::floor(lo[1]); cz <= std::floor(hi[1]); ++cz)
          for (double cx = std::floor(lo[0]); cx <= std::floor(hi[0]); ++cx) {
            ++pieces[t].copies;
            clipped.for_each_in(lo[0] - cx, hi[0] - cx, lo[1] - cz, hi[1] - cz, stamp, query++,
                                [&](std::uint32_t k) { mapper.map(clipped.polygon(k), cx, cz, pieces[t]); });
          }
      });
  }
  errors.rethrow();
  progress.finish();
  // Concatenated in macro-triangle order: the same mesh at any thread count.
  ShellMapping out;
  for (std::size_t t = 0; t < n; ++t) {
    Piece& p = pieces[t];
    const std::uint32_t base = static_cast<std::uint32_t>(out.mesh.positions.size() / 3);
    out.mesh.positions.insert(out.mesh.positions.end(), p.positions.begin(), p.positions.end());
    out.mesh.normals.insert(out.mesh.normals.end(), p.normals.begin(), p.normals.end());
    for (std::uint32_t k : p.indices) out.mesh.indices.push_back(base + k);
    if (o.record_edges) {
      out.vertex_edge.insert(out.vertex_edge.end(), p.vertex_edge.begin(), p.vertex_edge.end());
      out.macro_triangle.insert(out.macro_triangle.end(), p.indices.size() / 3, static_cast<std::uint32_t>(t));
    }
    out.tile_copies += p.copies;
    out.degenerate_footprints += degenerate[t];
    p = Piece{};
  }
  return out;
}

}  // namespace brt
