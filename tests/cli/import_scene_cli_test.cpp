// brt-compress import-scene as a user runs it: a hand-written glTF (its numbers known)
// becomes a scene file whose objects' meshes are the file's in world space, whose camera and
// light are the file's, which brt-render renders; bi-scale materials by name; bad requests
// refused naming what is wrong, writing nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/geometry/mesh_io.h"
#include "tests/support/gltf_files.h"
#include "tests/support/mesh_files.h"
#include "tests/support/run_command.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

test::CommandRun compress(const std::string& arguments) {
  return test::run_command(std::string(BRT_COMPRESS) + " " + arguments);
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(std::ifstream(path)); }

class ImportSceneCli : public testing::Test {
 protected:
  test::TempDir dir;
  void SetUp() override { test::write_text(dir.path("in.gltf"), test::two_quads_gltf(dir.path("in.bin"), true)); }
};

TEST_F(ImportSceneCli, AGltfBecomesASceneWithItsMeshesCameraAndLight) {
  const test::CommandRun r =
      compress("import-scene " + dir.path("in.gltf") + " -o " + dir.path("scene.json") + " --width 96");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 objects, 2 materials (0 bi-scale), its camera, 1 lights"), std::string::npos) << r.output;
  const nlohmann::json s = read_json(dir.path("scene.json"));
  // The camera: its node's position, glTF's -z, its vertical field of view, its aspect.
  const nlohmann::json& cam = s["camera"];
  EXPECT_EQ(cam["eye"], nlohmann::json({0.0, 1.0, 5.0}));
  EXPECT_EQ(cam["up"], nlohmann::json({0.0, 1.0, 0.0}));
  EXPECT_NEAR(cam["fov"].get<double>(), test::kCameraYfov * 180 / 3.14159265358979323846, 1e-5);  // (the file's float)
  EXPECT_EQ(cam["resolution"], nlohmann::json({96, 64}));
  const std::vector<double> look_at = cam["look_at"];
  EXPECT_EQ(look_at[0], 0.0);
  EXPECT_EQ(look_at[1], 1.0);
  EXPECT_LT(look_at[2], 5.0);  // in front of the eye, along -z
  // The sun: towards the light is up; its colour times its intensity.
  ASSERT_EQ(s["lights"].size(), 1u);
  EXPECT_EQ(s["lights"][0]["type"], "directional");
  const std::vector<double> d = s["lights"][0]["direction"];
  EXPECT_NEAR(d[0], 0, 1e-6);
  EXPECT_NEAR(d[1], 1, 1e-6);
  EXPECT_NEAR(d[2], 0, 1e-6);
  EXPECT_EQ(s["lights"][0]["irradiance"], nlohmann::json({2.0, 1.0, 0.5}));
  // The materials: Lambert of the base colour.
  EXPECT_EQ(s["materials"]["cloth"]["type"], "lambert");
  EXPECT_EQ(s["materials"]["cloth"]["albedo"], nlohmann::json({0.5, 0.25, 0.125}));
  // The objects: the tile's mesh under its node's transform, written as OBJ in world space,
  // uvs as the file's (v = 1 - t).
  ASSERT_EQ(s["objects"].size(), 2u);
  EXPECT_EQ(s["objects"][1]["name"], "tile");
  EXPECT_EQ(s["objects"][1]["material"], "tile");
  EXPECT_EQ(s["objects"][1]["mesh"], "scene_meshes/tile.obj");
  const TriangleMesh tile = load_mesh(dir.path("scene_meshes/tile.obj")).mesh;
  ASSERT_EQ(tile.vertex_count(), 4u);
  for (std::size_t v = 0; v < 4; ++v) {
    const Vec3 p = tile.position(v);
    bool corner = false;  // one of the file's corners, scaled by 2 and lifted by 1
    for (std::size_t k = 0; k < 4; ++k)
      corner =
          corner || (p.x == 2 * test::kQuadPositions[3 * k] && p.y == 1 && p.z == 2 * test::kQuadPositions[3 * k + 2] &&
                     tile.uvs[2 * v] == test::kQuadUv0[2 * k] && tile.uvs[2 * v + 1] == 1 - test::kQuadUv0[2 * k + 1]);
    EXPECT_TRUE(corner) << p.x << " " << p.y << " " << p.z;
  }
  // The scene renders.
  const test::CommandRun render = test::run_command(std::string(BRT_RENDER) + " -q " + dir.path("scene.json") +
                                                    " --spp 2 -o " + dir.path("render.exr"));
  EXPECT_EQ(render.exit_code, 0) << render.output;
}

TEST_F(ImportSceneCli, BiScaleMaterialsAreAssignedByName) {
  test::write_text(dir.path("fake.brt"), "an asset file");  // named, not read by import-scene
  const std::string out = dir.path("s.json");
  const test::CommandRun r = compress("import-scene " + dir.path("in.gltf") + " -o " + out +
                                      " --bi-scale tile=" + dir.path("fake.brt") + ":0.25");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = read_json(out)["materials"]["tile"];
  EXPECT_EQ(m["type"], "bi_scale");
  EXPECT_EQ(m["asset"], "fake.brt");
  EXPECT_EQ(m["tile_size"], 0.25);
  EXPECT_EQ(read_json(out)["materials"]["cloth"]["type"], "lambert");
}

TEST_F(ImportSceneCli, BadRequestsAreRefusedNamingWhatIsWrong) {
  const std::string out = dir.path("s.json");
  const auto refused = [&](const std::string& options, const std::string& message) {
    const test::CommandRun r = compress("import-scene " + dir.path("in.gltf") + " -o " + out + " " + options);
    EXPECT_EQ(r.exit_code, 1) << options;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << options;
    EXPECT_FALSE(std::filesystem::exists(dir.path("s_meshes"))) << options;  // no folder, no meshes
  };
  test::write_text(dir.path("a.brt"), "x");
  refused(
      "--bi-scale wool=" + dir.path("a.brt") + ":1",
      "--bi-scale wool: " + dir.path("in.gltf") + " has no material of that name (its objects use 'cloth', 'tile')");
  refused("--bi-scale tile=" + dir.path("a.brt"), "expected MATERIAL=ASSET.brt:TILE_SIZE");
  refused("--bi-scale tile=" + dir.path("a.brt") + ":-1", "expected MATERIAL=ASSET.brt:TILE_SIZE");
  refused("--bi-scale tile=" + dir.path("none.brt") + ":1", "none.brt");
  refused("--uv-set 3", "no uv set 3");
  const test::CommandRun missing = compress("import-scene " + dir.path("nothing.gltf") + " -o " + out);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("nothing.gltf: no such file"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace brt
