// Geometry inputs: OpenVDB level sets meshed at load, and height-field displacement (and
// that it reads a height image as a meso height tile does).
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cmath>

#include "core/geometry/displacement.h"
#include "core/geometry/vdb_mesh.h"
#include "core/image/image_io.h"
#include "core/meso/tile_geometry.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

TEST(VdbMesh, SphereLevelSetMeshesOntoItsRadius) {
  test::TempDir dir;
  openvdb::initialize();
  openvdb::FloatGrid::Ptr sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(0.5f, {0.1f, 0, 0}, 0.02f);
  sphere->setName("surface");
  openvdb::io::File(dir.path("ball.vdb")).write({sphere});
  const TriangleMesh mesh = mesh_level_set(dir.path("ball.vdb"), "surface");
  ASSERT_GT(mesh.triangle_count(), 1000u);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    ASSERT_NEAR(length(mesh.position(v) - Vec3{0.1, 0, 0}), 0.5, 0.01);  // half a voxel
  EXPECT_EQ(mesh_level_set(dir.path("ball.vdb"), "").triangle_count(), mesh.triangle_count());
  const std::string missing = test::error_of([&] { mesh_level_set(dir.path("ball.vdb"), "density"); });
  EXPECT_NE(missing.find("no grid named 'density' (grids: surface)"), std::string::npos) << missing;
  const std::string absent = test::error_of([&] { mesh_level_set(dir.path("none.vdb"), ""); });
  EXPECT_NE(absent.find("no such file"), std::string::npos) << absent;
}

// One height image, two uses: a plane displaced by it (scene key displacement.height) and a
// meso height tile made from it are the same surface. At every texel centre, where both
// are exact (the tile's vertices; the plane's subdivision vertices at 16 per side), the
// heights agree; an image asymmetric in both axes catches a mirrored reading.
TEST(Displacement, APlaneDisplacedByAnImageIsTheHeightTileOfThatImage) {
  test::TempDir dir;
  Image height(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const double h = 0.05 * x + 0.11 * y + 0.02 * x * y;
      height.set(x, y, {h, h, h});
    }
  write_image(height, dir.path("height.exr"));
  TriangleMesh plane;
  plane.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
  plane.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  plane.uvs = {0, 0, 1, 0, 1, 1, 0, 1};  // uv = (x, z), as tile coordinates (s, t) = (x, z)
  plane.indices = {0, 3, 2, 0, 2, 1};
  const TriangleMesh displaced = displace(plane, height, 1.0, 16, "test");
  const TriangleMesh tile = height_field_tile(dir.path("height.exr"), 1.0);
  auto height_at = [](const TriangleMesh& m, double x, double z) {
    for (std::size_t v = 0; v < m.vertex_count(); ++v)
      if (std::fabs(m.positions[3 * v] - x) < 1e-6 && std::fabs(m.positions[3 * v + 2] - z) < 1e-6)
        return double(m.positions[3 * v + 1]);
    return std::nan("");
  };
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const double s = (i + 0.5) / 8, t = (j + 0.5) / 8;
      const double tile_height = height_at(tile, s, t), plane_height = height_at(displaced, s, t);
      ASSERT_FALSE(std::isnan(tile_height) || std::isnan(plane_height)) << i << " " << j;
      ASSERT_NEAR(plane_height, tile_height, 1e-5) << i << " " << j;
      ASSERT_NEAR(tile_height, luminance(height.at(i, j)), 1e-5) << i << " " << j;
    }
}

TEST(Displacement, MovesVerticesAlongNormalsByTheHeightField) {
  TriangleMesh quad;
  quad.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
  quad.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
  quad.uvs = {0, 0, 1, 0, 1, 1, 0, 1};
  quad.indices = {0, 3, 2, 0, 2, 1};
  Image height(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) height.set(x, y, {1.0 * x, 1.0 * x, 1.0 * x});  // luminance = x
  const TriangleMesh out = displace(quad, height, 0.1, 8, "test");
  EXPECT_EQ(out.triangle_count(), 2u * 64u);
  for (std::size_t v = 0; v < out.vertex_count(); ++v) {
    const double expected = 0.1 * sample_height(height, out.uvs[2 * v], out.uvs[2 * v + 1]);
    ASSERT_NEAR(out.positions[3 * v + 1], expected, 1e-6);
  }
  // Bilinear and wrapping: halfway between texel centres 2 and 3 is 2.5; u = 0 blends 7 and 0.
  EXPECT_NEAR(sample_height(height, 3.0 / 8, 0.5), 2.5, 1e-12);
  EXPECT_NEAR(sample_height(height, 0.0, 0.5), 3.5, 1e-12);
  TriangleMesh no_uvs = quad;
  no_uvs.uvs.clear();
  EXPECT_NE(test::error_of([&] { displace(no_uvs, height, 0.1, 2, "m.obj"); }).find("m.obj: displacement needs"),
            std::string::npos);
}

}  // namespace
}  // namespace brt
