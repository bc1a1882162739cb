#include "core/meso/direction_interpolation.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <utility>

#include "core/util/error.h"

namespace brt {
namespace {

// Triangles of the convex hull of `points` (Qhull, triangulated output), as point indices.
std::vector<std::array<std::uint32_t, 3>> convex_hull(const std::vector<Vec3>& points) {
  std::vector<coordT> coordinates;
  for (const Vec3& p : points) coordinates.insert(coordinates.end(), {p.x, p.y, p.z});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  // Qhull's own messages would go to this stream; ours name the failure instead.
  FILE* quiet = std::fopen("/dev/null", "w");
  if (!quiet) throw Error("cannot open /dev/null for Qhull's messages");
  qh_zero(qh, quiet);
  char flags[] = "qhull Qt";
  const int failed =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, flags, nullptr, quiet);
  std::vector<std::array<std::uint32_t, 3>> triangles;
  if (!failed) {
    facetT* facet;
    FORALLfacets {
      std::array<std::uint32_t, 3> t{};
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) t[k] = static_cast<std::uint32_t>(qh_pointid(qh, vertex->point));
        ++k;
      }
      if (k == 3) triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(quiet);
  if (failed) throw Error(fmt::format("cannot triangulate {} directions (Qhull error {})", points.size() - 1, failed));
  return triangles;
}

// Rows of the inverse of the matrix with columns a, b, c (cofactors over the determinant).
bool invert(Vec3 a, Vec3 b, Vec3 c, Vec3 rows[3]) {
  const double det = dot(a, cross(b, c));
  if (!(std::fabs(det) > 1e-14)) return false;
  rows[0] = (1 / det) * cross(b, c);
  rows[1] = (1 / det) * cross(c, a);
  rows[2] = (1 / det) * cross(a, b);
  return true;
}

// The octahedral map's fold between the lower hemisphere's (x, z) / |d|_1 and its place
// outside the inner diamond; it is its own inverse.
std::pair<double, double> octahedral_fold(double a, double b) {
  return {(1 - std::fabs(b)) * (a < 0 ? -1 : 1), (1 - std::fabs(a)) * (b < 0 ? -1 : 1)};
}

}  // namespace

DirectionInterpolator::DirectionInterpolator(const std::vector<Vec3>& directions) : directions_(directions) {
  for (std::size_t i = 0; i < directions.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (dot(directions[i], directions[j]) > 1 - 1e-12)
        throw Error(
            fmt::format("directions {} and {} are the same ({:.6f}, {:.6f}, {:.6f}): expected distinct directions", j,
                        i, directions[i].x, directions[i].y, directions[i].z));
  if (directions.size() < 3) return;  // nearest direction
  std::vector<Vec3> points = directions;
  // A hemisphere's hull needs a closing point below; a set reaching below closes itself.
  if (std::all_of(directions.begin(), directions.end(), [](Vec3 d) { return d.y > 0; })) points.push_back({0, -1, 0});
  for (const auto& t : convex_hull(points)) {
    Triangle tri;
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      const bool pole = t[k] == directions.size();
      tri.vertex[k] = pole ? kPole : t[k];
      v[k] = points[t[k]];
    }
    if (invert(v[0], v[1], v[2], tri.inverse_rows)) triangles_.push_back(tri);
  }
  link_neighbours();
  // Each cell starts at the triangle holding its centre, decoded from octahedral (a, b).
  start_.resize(std::size_t(kGridSide) * kGridSide);
  for (int j = 0; j < kGridSide; ++j)
    for (int i = 0; i < kGridSide; ++i) {
      const double a = 2 * (i + 0.5) / kGridSide - 1, b = 2 * (j + 0.5) / kGridSide - 1;
      const double y = 1 - std::fabs(a) - std::fabs(b);
      const auto [x, z] = y >= 0 ? std::pair{a, b} : octahedral_fold(a, b);
      start_[std::size_t(j) * kGridSide + i] = search(normalized(Vec3{x, y, z}));
    }
}

void DirectionInterpolator::link_neighbours() {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<std::uint32_t, int>> open_edges;
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    Triangle& tri = triangles_[t];
    tri.neighbour = {kNone, kNone, kNone};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri.vertex[(k + 1) % 3], b = tri.vertex[(k + 2) % 3];
      const auto key = std::minmax(a, b);
      const auto other = open_edges.find(key);
      if (other == open_edges.end()) {
        open_edges[key] = {t, k};
        continue;
      }
      tri.neighbour[k] = other->second.first;
      triangles_[other->second.first].neighbour[other->second.second] = t;
      open_edges.erase(other);
    }
  }
}

// Octahedral coordinates in [-1, 1]^2 (the upper hemisphere the inner diamond, the lower
// folded outside it): no trigonometry on the lookup path.
std::size_t DirectionInterpolator::cell(Vec3 d) {
  const double norm1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z), scale = norm1 > 0 ? 1 / norm1 : 0;
  double a = d.x * scale, b = d.z * scale;
  if (d.y < 0) std::tie(a, b) = octahedral_fold(a, b);
  auto index = [](double x) {  // NaN (a non-finite direction) goes to cell 0: any start does
    const double i = std::floor((x + 1) / 2 * kGridSide);
    return i >= 0 ? std::min(kGridSide - 1, static_cast<int>(i)) : 0;
  };
  return std::size_t(index(b)) * kGridSide + std::size_t(index(a));
}

// The triangle whose weights' smallest is largest (all non-negative inside it; taking the
// best also absorbs rounding on shared edges).
std::uint32_t DirectionInterpolator::search(Vec3 d) const {
  std::uint32_t best = 0;
  double best_min = -1e300;
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    const Triangle& tri = triangles_[t];
    const double m = std::min({dot(tri.inverse_rows[0], d), dot(tri.inverse_rows[1], d), dot(tri.inverse_rows[2], d)});
    if (m > best_min) {
      best_min = m, best = t;
      if (m >= 0) break;
    }
  }
  return best;
}

// The visibility walk from the direction's grid cell; a full search if it meets a gap (a
// degenerate triangle left out) or does not end within as many steps as there are triangles.
// `b` gets the direction's barycentrics in the triangle found.
std::uint32_t DirectionInterpolator::locate(Vec3 d, double b[3]) const {
  std::uint32_t t = start_[cell(d)];
  for (std::size_t step = 0; step <= triangles_.size(); ++step) {
    const Triangle& tri = triangles_[t];
    for (int k = 0; k < 3; ++k) b[k] = dot(tri.inverse_rows[k], d);
    const int k = b[0] <= b[1] ? (b[0] <= b[2] ? 0 : 2) : (b[1] <= b[2] ? 1 : 2);  // the most negative
    if (b[k] >= 0) return t;
    if (tri.neighbour[k] == kNone) break;
    t = tri.neighbour[k];
  }
  t = search(d);
  for (int k = 0; k < 3; ++k) b[k] = dot(triangles_[t].inverse_rows[k], d);
  return t;
}

DirectionWeights DirectionInterpolator::weights(Vec3 d) const {
  DirectionWeights w;
  if (triangles_.empty()) {  // one or two directions: the nearest
    std::uint32_t best = 0;
    for (std::uint32_t i = 1; i < directions_.size(); ++i)
      if (dot(directions_[i], d) > dot(directions_[best], d)) best = i;
    w.index[0] = best;
    w.weight[0] = 1;
    return w;
  }
  double b[3];
  const Triangle* best = &triangles_[locate(d, b)];
  double sum = 0;
  int slot = 0;
  for (int k = 0; k < 3; ++k) {
    if (best->vertex[k] == kPole) continue;  // clamped at the outermost ring
    w.index[slot] = best->vertex[k];
    w.weight[slot] = std::max(0.0, b[k]);
    sum += w.weight[slot];
    ++slot;
  }
  if (!(sum > 0)) {  // on the pole's side of a ring direction: that direction
    w.weight = {1, 0, 0};
    return w;
  }
  const double scale = 1 / sum;
  for (double& x : w.weight) x *= scale;
  return w;
}

}  // namespace brt
