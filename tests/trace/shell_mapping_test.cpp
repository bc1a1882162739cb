// Explicit meso-geometry over surfaces (core/meso/shell_mapping.h): where the mapped points
// lie, how much surface there is, and that inside a chart the mapping has no cracks.
#include "core/meso/shell_mapping.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/geometry/procedural_meshes.h"
#include "core/image/image_io.h"
#include "core/math/constants.h"
#include "core/meso/tile_coordinates.h"
#include "core/meso/tile_geometry.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

// A smooth, periodic, asymmetric height field of W x H texels (luminance in [0, 1]).
Image wavy_height(int w, int h) {
  Image image(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double v = 0.5 + 0.3 * std::sin(kTwoPi * (i + 0.5) / w) * std::cos(kTwoPi * 2 * (j + 0.5) / h) +
                       0.2 * std::sin(kTwoPi * (j + 0.5) / h);
      image.set(i, j, {v, v, v});
    }
  return image;
}

// The height-field tile's own surface, piecewise linear over its texel-centred grid, at
// tile coordinates (s, t): the same triangles height_field_tile builds.
double tile_height(const Image& image, double scale, double s, double t) {
  const int w = image.width, h = image.height;
  const double x = s * w - 0.5, z = t * h - 0.5;
  const double i0 = std::floor(x), j0 = std::floor(z), fx = x - i0, fz = z - j0;
  auto at = [&](double i, double j) {
    const int ii = ((static_cast<int>(i) % w) + w) % w, jj = ((static_cast<int>(j) % h) + h) % h;
    return scale * luminance(image.at(ii, jj));
  };
  const double a = at(i0, j0), b = at(i0 + 1, j0), c = at(i0 + 1, j0 + 1), d = at(i0, j0 + 1);
  // Triangles (i,j)-(i,j+1)-(i+1,j+1) (fz >= fx) and (i,j)-(i+1,j+1)-(i+1,j).
  return fz >= fx ? a + fx * (c - d) + fz * (d - a) : a + fx * (b - a) + fz * (c - b);
}

double mesh_area(const TriangleMesh& m) {
  double area = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* i = &m.indices[3 * t];
    area += 0.5 * length(cross(m.position(i[1]) - m.position(i[0]), m.position(i[2]) - m.position(i[0])));
  }
  return area;
}

struct SphereCase {
  static constexpr double kRadius = 1, kScale = 0.3;
  test::TempDir dir;
  Image height = wavy_height(12, 10);
  TriangleMesh tile;
  TileSource source;
  ShellMappingOptions options;
  TriangleMesh sphere = uv_sphere(kRadius, 96, 48);

  SphereCase() {
    write_image(height, dir.path("height.exr"));
    tile = height_field_tile(dir.path("height.exr"), kScale);
    record_geometry(source, tile);
    options.tile_size = kTwoPi * kRadius / 8;  // 8 tiles around: continuous across the seam
    options.shell_top = source.shell_top;
  }
};

TEST(ShellMapping, SphereHeightFieldLiesInItsShellAndKeepsItsArea) {
  SphereCase c;
  const ShellMapping shell = map_tile_over_surface(c.sphere, c.tile, c.options);
  ASSERT_GT(shell.mesh.triangle_count(), 10000u);
  const double h = (c.source.shell_top - c.source.shell_bottom) * c.options.tile_size;
  // The macro sphere is a polyhedron: its flat triangles lie inside the sphere by their sagitta.
  const double sagitta = c.kRadius * (1 - std::cos(kPi / 48));
  for (std::size_t v = 0; v < shell.mesh.vertex_count(); ++v) {
    const double depth = c.kRadius - length(shell.mesh.position(v));
    ASSERT_GE(depth, -1e-5) << v;
    ASSERT_LE(depth, h + sagitta + 1e-5) << v;
  }
  // Area of the surface r(theta, phi) = R - tile_size * (top - height(u / tile, v / tile)),
  // u = R phi, v = R theta, by the midpoint rule: |X_theta x X_phi| =
  // r sqrt(r^2 sin^2 theta + r_phi^2 + r_theta^2 sin^2 theta).
  const int nt = 1500, np = 3000;
  const double dt = kPi / nt, dp = kTwoPi / np, e = 1e-6;
  auto radius = [&](double theta, double phi) {
    const double s = c.kRadius * phi / c.options.tile_size, t = c.kRadius * theta / c.options.tile_size;
    return c.kRadius - c.options.tile_size * (c.source.shell_top - tile_height(c.height, c.kScale, s, t));
  };
  double area = 0;
  for (int i = 0; i < nt; ++i)
    for (int k = 0; k < np; ++k) {
      const double theta = (i + 0.5) * dt, phi = (k + 0.5) * dp, r = radius(theta, phi);
      const double r_t = (radius(theta + e, phi) - radius(theta - e, phi)) / (2 * e);
      const double r_p = (radius(theta, phi + e) - radius(theta, phi - e)) / (2 * e);
      const double st = std::sin(theta);
      area += r * std::sqrt(r * r * st * st + r_p * r_p + r_t * r_t * st * st) * dt * dp;
    }
  EXPECT_NEAR(mesh_area(shell.mesh) / area, 1.0, 0.01);
}

TEST(ShellMapping, ClippedEdgesOnSharedMacroEdgesHaveIdenticalTwins) {
  SphereCase c;
  c.options.record_edges = true;
  const ShellMapping shell = map_tile_over_surface(c.sphere, c.tile, c.options);
  // Macro edges with two triangles (the seam and the poles have duplicated vertices).
  std::map<std::uint64_t, int> macro_edges;
  for (std::size_t t = 0; t < c.sphere.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = c.sphere.indices[3 * t + k], b = c.sphere.indices[3 * t + (k + 1) % 3];
      ++macro_edges[std::min(a, b) << 32 | std::max(a, b)];
    }
  // Every output edge along an interior macro edge, by exact endpoints -> macro triangles.
  using Key = std::array<float, 6>;
  std::map<Key, std::vector<std::uint32_t>> along;
  for (std::size_t t = 0; t < shell.mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = shell.mesh.indices[3 * t + k], b = shell.mesh.indices[3 * t + (k + 1) % 3];
      const std::uint64_t ea = shell.vertex_edge[a], eb = shell.vertex_edge[b];
      if (ea != eb || ea == UINT64_MAX || macro_edges[ea] != 2) continue;
      Key key;
      const float* pa = &shell.mesh.positions[3 * a];
      const float* pb = &shell.mesh.positions[3 * b];
      if (std::equal(pa, pa + 3, pb)) continue;  // zero length: covers nothing
      const bool swap = std::lexicographical_compare(pb, pb + 3, pa, pa + 3);
      for (int d = 0; d < 3; ++d) key[d] = swap ? pb[d] : pa[d], key[3 + d] = swap ? pa[d] : pb[d];
      along[key].push_back(shell.macro_triangle[t]);
    }
  ASSERT_GT(along.size(), 5000u);
  // Both macro triangles of the edge produce it (where the edge runs along a tile's cell
  // boundary, each side has it from the tile copies on both sides of that boundary).
  std::size_t unmatched = 0;
  for (auto& [key, triangles] : along) {
    std::sort(triangles.begin(), triangles.end());
    if (std::unique(triangles.begin(), triangles.end()) - triangles.begin() != 2) ++unmatched;
  }
  EXPECT_EQ(unmatched, 0u) << "of " << along.size() << " clipped edges on macro edges";
}

// Texel (i, j) of a height-field image is tile point ((i + 0.5) / W, (j + 0.5) / H), and
// mapped over a plane whose uv follow x and z it lands where tile_coordinates says.
TEST(ShellMapping, HeightFieldTexelsLandWhereTileCoordinatesSay) {
  test::TempDir dir;
  Image height(8, 8);
  height.set(2, 5, {1, 1, 1});  // one raised texel, off every diagonal and axis of symmetry
  write_image(height, dir.path("spike.exr"));
  const TriangleMesh tile = height_field_tile(dir.path("spike.exr"), 0.25);
  TileSource source;
  record_geometry(source, tile);
  ShellMappingOptions o;
  o.tile_size = 0.5;
  o.shell_top = source.shell_top;
  const TriangleMesh plane = ground_plane(2, 4);  // 4 x 4 tiles, uv = (x, z) + 1
  const ShellMapping shell = map_tile_over_surface(plane, tile, o);
  // The surface's highest points are the spike's apices, one per tile.
  std::map<std::array<float, 3>, int> apices;  // the output repeats a point once per triangle
  for (std::size_t v = 0; v < shell.mesh.vertex_count(); ++v) {
    const Vec3 p = shell.mesh.position(v);
    if (std::fabs(p.y) > 1e-6) continue;  // the top of the shell: only the apex reaches it
    const TileCoordinates tc = tile_coordinates(p.x + 1, p.z + 1, o.tile_size);
    EXPECT_EQ(texel_index(tc.s, 8), 2);
    EXPECT_EQ(texel_index(tc.t, 8), 5);
    EXPECT_NEAR(tc.s, texel_centre(2, 8), 1e-6);
    EXPECT_NEAR(tc.t, texel_centre(5, 8), 1e-6);
    ++apices[{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}];
  }
  EXPECT_EQ(apices.size(), 16u);
}

TEST(ShellMapping, SameMeshAtAnyThreadCount) {
  SphereCase c;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ShellMapping one = map_tile_over_surface(c.sphere, c.tile, c.options);
  omp_set_num_threads(std::max(2, threads));
  const ShellMapping many = map_tile_over_surface(c.sphere, c.tile, c.options);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.mesh.positions, many.mesh.positions);
  EXPECT_EQ(one.mesh.normals, many.mesh.normals);
  EXPECT_EQ(one.mesh.indices, many.mesh.indices);
}

TEST(ShellMapping, RefusesBadTileSizesAndMeshesWithoutUvs) {
  SphereCase c;
  for (double bad : {0.0, -1.0, std::nan("")}) {
    c.options.tile_size = bad;
    const std::string e = test::error_of([&] { map_tile_over_surface(c.sphere, c.tile, c.options); });
    EXPECT_NE(e.find("expected a positive finite world length"), std::string::npos) << e;
  }
  c.options.tile_size = 1e-4;
  const std::string tiny = test::error_of([&] { map_tile_over_surface(c.sphere, c.tile, c.options); });
  EXPECT_NE(tiny.find("give a larger tile_size"), std::string::npos) << tiny;
  c.options.tile_size = 1;
  TriangleMesh no_uvs = c.sphere;
  no_uvs.uvs.clear();
  const std::string e = test::error_of([&] { map_tile_over_surface(no_uvs, c.tile, c.options); });
  EXPECT_NE(e.find("no uvs"), std::string::npos) << e;
}

}  // namespace
}  // namespace brt
