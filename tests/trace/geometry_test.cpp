// Geometry inputs: OpenVDB level sets meshed at load, and height-field displacement.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cmath>

#include "core/geometry/displacement.h"
#include "core/geometry/vdb_mesh.h"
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
