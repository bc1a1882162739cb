#include "core/meso/direction_interpolation.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  points.push_back({0, -1, 0});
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
  // The enclosing triangle: all three weights non-negative (the most negative weight is
  // largest there; taking the best also absorbs rounding on shared edges).
  const Triangle* best = nullptr;
  double best_min = -1e300, b[3] = {0, 0, 0};
  for (const Triangle& t : triangles_) {
    const double w0 = dot(t.inverse_rows[0], d), w1 = dot(t.inverse_rows[1], d), w2 = dot(t.inverse_rows[2], d);
    const double m = std::min({w0, w1, w2});
    if (m > best_min) {
      best_min = m, best = &t;
      b[0] = w0, b[1] = w1, b[2] = w2;
      if (m >= 0) break;
    }
  }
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
  for (double& x : w.weight) x /= sum;
  return w;
}

}  // namespace brt
