#include "core/geometry/procedural_meshes.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math/constants.h"

namespace brt {
namespace {

// Two triangles per grid quad of an (nx + 1) x (nz + 1) vertex grid, counter-clockwise
// seen from the side the caller's positions make the front.
void grid_indices(TriangleMesh& m, int nx, int nz) {
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i)
      m.indices.insert(m.indices.end(),
                       {id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i + 1, j)});
}

void push(std::vector<float>& v, Vec3 p) {
  v.insert(v.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
}

// The grid over the x-z square of side `size` whose lines are at `lines` along both axes.
TriangleMesh grid_plane(double size, const std::vector<double>& lines) {
  TriangleMesh m;
  for (double z : lines)
    for (double x : lines) {
      push(m.positions, {x, 0, z});
      push(m.normals, {0, 1, 0});
      m.uvs.insert(m.uvs.end(), {static_cast<float>(x + size / 2), static_cast<float>(z + size / 2)});
    }
  const int n = static_cast<int>(lines.size()) - 1;
  grid_indices(m, n, n);
  return m;
}

}  // namespace

TriangleMesh ground_plane(double size, int n) {
  std::vector<double> lines;
  for (int i = 0; i <= n; ++i) lines.push_back(size * (static_cast<double>(i) / n - 0.5));
  return grid_plane(size, lines);
}

TriangleMesh graded_ground_plane(double size, double fine, int n) {
  std::vector<double> half;  // lines at x >= 0, from the centre out
  const double step = fine / n;
  for (int i = n % 2; i <= n; i += 2) half.push_back(0.5 * i * step);
  for (double width = 1.3 * step; half.back() < size / 2; width *= 1.3)
    half.push_back(std::min(size / 2, half.back() + width));
  // The last ring is at least half as wide as the one before (no sliver at the edge).
  const std::size_t k = half.size();
  if (k >= 3 && half[k - 1] - half[k - 2] < 0.5 * (half[k - 2] - half[k - 3])) half.erase(half.end() - 2);
  std::vector<double> lines;
  for (auto it = half.rbegin(); it != half.rend(); ++it)
    if (*it > 0) lines.push_back(-*it);
  lines.insert(lines.end(), half.begin(), half.end());
  return grid_plane(size, lines);
}

TriangleMesh uv_sphere(double r, int segments, int rings) {
  TriangleMesh m;
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i <= segments; ++i) {
      const double phi = kTwoPi * i / segments, theta = kPi * j / rings;
      const Vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      push(m.positions, r * n);
      push(m.normals, n);
      m.uvs.insert(m.uvs.end(), {static_cast<float>(r * phi), static_cast<float>(r * theta)});
    }
  // Grid (i = phi, j = theta): counter-clockwise seen from outside.
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (segments + 1) + i); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      if (j > 0) m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      if (j + 1 < rings) m.indices.insert(m.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TriangleMesh draped_cloth(int n) {
  constexpr double kRadius = 0.5, kWrap = 0.8 * kRadius * kPi / 2;  // arc length on the sphere
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = 2.0 * i / n - 1, z = 2.0 * j / n - 1;
      const double rho = std::hypot(x, z), alpha = std::atan2(z, x);
      const Vec3 radial{std::cos(alpha), 0, std::sin(alpha)};
      const double a = std::min(rho, kWrap) / kRadius;  // polar angle on the sphere
      Vec3 p = kRadius * (std::sin(a) * radial + Vec3{0, std::cos(a), 0});
      if (rho > kWrap) {  // hanging on along the tangent, in folds that gather the hem
        const double hang = rho - kWrap;
        const Vec3 tangent = std::cos(a) * radial + Vec3{0, -std::sin(a), 0};
        const Vec3 side{-std::sin(alpha), 0, std::cos(alpha)};
        p = p + hang * tangent + (0.12 * hang * std::sin(8 * alpha)) * radial +
            (0.04 * hang * std::cos(8 * alpha)) * side;
      }
      push(m.positions, p);
      m.uvs.insert(m.uvs.end(), {static_cast<float>(x + 1), static_cast<float>(z + 1)});
    }
  grid_indices(m, n, n);
  compute_vertex_normals(m);
  return m;
}

}  // namespace brt
