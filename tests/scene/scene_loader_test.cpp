// Scene files: what loads, and every kind of mistake refused naming file and key path.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/geometry/mesh_io.h"
#include "core/image/image_io.h"
#include "core/scene/scene.h"
#include "core/scene/scene_description.h"
#include "tests/support/error_of.h"
#include "tests/support/gltf_files.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

class SceneLoader : public testing::Test {
 protected:
  test::TempDir dir;
  void SetUp() override { test::write_quad_obj(dir.path("quad.obj"), 1, 0); }
  std::string error(const std::string& json) {
    return test::error_of([&] { parse_scene(json, "s.json", dir.path("")); });
  }
};

const char* kCamera = R"("camera": {"eye": [0, 1, 3], "look_at": [0, 0, 0]})";

TEST_F(SceneLoader, ReadsEveryPart) {
  const Scene s = parse_scene(std::string("{") + kCamera + R"(,
    "environment": {"color": [0.1, 0.2, 0.3], "scale": 2, "rotation": 90},
    "lights": [{"type": "point", "position": [1, 2, 3], "intensity": [4, 4, 4]},
               {"type": "directional", "direction": [0, 2, 0]}],
    "materials": {"a": {"type": "conductor", "roughness": 0.5}, "b": {"type": "emitter", "radiance": [2, 2, 2]}},
    "objects": [{"mesh": "quad.obj", "material": "a", "transform": {"scale": [2, 1, 1], "rotate": [0, 90, 0], "translate": [0, 1, 0]}},
                {"name": "lamp", "mesh": "quad.obj", "material": "b"}],
    "integrator": {"max_depth": 3, "rr_depth": 2}})",
                              "s.json", dir.path(""));
  EXPECT_EQ(s.lights.size(), 2u);
  EXPECT_DOUBLE_EQ(s.lights[1].vector.y, 1.0);  // normalised
  EXPECT_EQ(s.materials[0].bsdf.type, Bsdf::Type::conductor);
  EXPECT_EQ(s.objects[1].name, "lamp");
  EXPECT_EQ(s.integrator.max_depth, 3);
  // Scale x by 2, rotate 90 degrees about y (x -> -z), lift by 1: corner (1, 0, 1) -> (1, 1, -2).
  const Bounds b = bounds_of(s.objects[0].mesh);
  EXPECT_NEAR(b.lo.z, -2, 1e-6);
  EXPECT_NEAR(b.hi.z, 2, 1e-6);
  EXPECT_NEAR(b.hi.x, 1, 1e-6);
  EXPECT_NEAR(b.lo.y, 1, 1e-6);
}

TEST_F(SceneLoader, ErrorsNameTheFileAndKeyPath) {
  const std::string objects = R"("objects": [{"mesh": "quad.obj", "material": "m"}])";
  const std::string materials = R"("materials": {"m": {"type": "lambert"}})";
  struct Case {
    std::string json, expected;
  };
  const std::vector<Case> cases = {
      {"{" + objects + "}", "s.json: camera: missing"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "extra": 1})", "s.json: extra: unknown key"},
      {std::string("{") + kCamera + "," + materials +
           R"(, "objects": [{"mesh": "quad.obj", "material": "m", "colour": 1}]})",
       "s.json: objects[0].colour: unknown key"},
      {std::string("{") + kCamera + "," + materials + R"(, "objects": [{"mesh": "nope.obj", "material": "m"}]})",
       "objects[0].mesh: no such file"},
      {std::string("{") + kCamera + "," + materials + R"(, "objects": [{"mesh": "quad.obj", "material": "x"}]})",
       "objects[0].material: no material named 'x'"},
      {std::string("{") + kCamera + "," + materials + R"(, "objects": [{"mesh": "quad.obj"}]})",
       "objects[0].material: missing"},
      {std::string("{") + kCamera + R"(, "materials": {"m": {"type": "lambert", "albedo": [2, 0, 0]}},)" + objects +
           "}",
       "materials.m.albedo: expected values in [0, 1]"},
      {std::string("{") + kCamera + R"(, "materials": {"m": {"type": "velvet"}},)" + objects + "}",
       "materials.m.type: expected 'lambert'"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "lights": [{"type": "spot"}]})",
       "lights[0].type"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "integrator": {"max_depth": "8"}})",
       "integrator.max_depth: expected an integer"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "integrator": {"max_depth": 4294967297}})",
       "integrator.max_depth: expected an integer in"},
      {R"({"camera": {"eye": [0, 1, 2], "look_at": [0, 0, 0], "resolution": [4294967312, 12]},)" + materials + "," +
           objects + "}",
       "camera.resolution: expected an array of 2 positive integers"},
      {R"({"camera": {"eye": [0, 1], "look_at": [0, 0, 0]},)" + materials + "," + objects + "}",
       "camera.eye: expected an array of 3 numbers"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "environment": {"map": "sky.exr"}})",
       "environment.map: no such file"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "environment": {}})", "environment.map"},
      {std::string("{") + kCamera + "," + materials +
           R"(, "objects": [{"meso": {"tile": "quad.obj", "repeat": [2, 0]}, "material": "m"}]})",
       "objects[0].meso.repeat: expected an array of 2 positive integers"},
      {"{ not json", "s.json: not valid JSON"},
      {std::string("{") + kCamera + "," + materials + "," + objects + R"(, "integrator": {"max_depth": 1e999}})",
       "s.json: not valid JSON"},
      {R"({"camera": {"eye": [0, 1, 2], "look_at": [0, 0, 0], "resolution": [100000, 100000]},)" + materials + "," +
           objects + "}",
       "camera.resolution: expected at most 32768 pixels per side"},
      // Camera bases Embree would assert on, and geometry beyond what float32 rays resolve.
      {R"({"camera": {"eye": [0, 1, 2], "look_at": [0, 0, 0], "up": [0, 0, 0]},)" + materials + "," + objects + "}",
       "camera.up: expected a non-zero vector"},
      {R"({"camera": {"eye": [0, 1, 2], "look_at": [0, 0, 0], "up": [1e-320, 0, 0]},)" + materials + "," + objects +
           "}",
       "camera.up: expected a non-zero vector"},
      {R"({"camera": {"eye": [0, 2e-9, 4e-9], "look_at": [0, 0, 0], "up": [0, 1, 2]},)" + materials + "," + objects +
           "}",
       "camera.up: must not be parallel"},
      {R"({"camera": {"eye": [1e30, 1, 2], "look_at": [0, 0, 0]},)" + materials + "," + objects + "}",
       "camera.eye: expected coordinates within"},
      {std::string("{") + kCamera + "," + materials +
           R"(, "objects": [{"mesh": "quad.obj", "material": "m", "transform": {"scale": 1e300}}]})",
       "objects[0].transform: vertex 0 lies at"},
      {std::string("{") + kCamera + "," + materials +
           R"(, "objects": [{"mesh": "quad.obj", "material": "m", "transform": {"translate": [1e20, 0, 0]}}]})",
       "objects[0].transform: vertex 0 lies at"},
      {std::string("{") + kCamera + "," + materials +
           R"(, "objects": [{"meso": {"tile": "quad.obj", "repeat": [2, 2]}, "material": "m", "transform": {"scale": 1e300}}]})",
       "objects[0].meso.tile: vertex 0 lies at"},
      {std::string("{") + kCamera + "," + materials + R"(, "objects": [{"mesh": "bad_normal.obj", "material": "m"}]})",
       "bad_normal.obj: a face refers to normal 99, but the file has 1"},
      {std::string("{") + kCamera + "," + materials + R"(, "objects": [{"mesh": "bad_uv.obj", "material": "m"}]})",
       "bad_uv.obj: a face refers to texture coordinate 7, but the file has 1"},
  };
  test::write_text(dir.path("bad_normal.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//99 2//1 3//1\n");
  test::write_text(dir.path("bad_uv.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/7 3/1\n");
  for (const Case& c : cases) {
    const std::string e = error(c.json);
    EXPECT_NE(e.find(c.expected), std::string::npos) << "got: " << e << "\nfor: " << c.json;
  }
}

TEST_F(SceneLoader, MesoTilesAreInstancedOverACentredPatch) {
  const Scene s = parse_scene(std::string("{") + kCamera + R"(,
    "materials": {"m": {"type": "lambert"}},
    "objects": [{"meso": {"tile": "quad.obj", "period": [2, 2], "repeat": [3, 2]}, "material": "m",
                 "transform": {"scale": 0.5}}]})",
                              "s.json", dir.path(""));
  const SceneObject& o = s.objects[0];
  ASSERT_EQ(o.instances.size(), 6u);
  // The tile spans [-1, 1]; copies start at -3 * 2 / 2 = -3 in tile units, times scale 0.5.
  EXPECT_NEAR(o.instances[0].point({-1, 0, -1}).x, -1.5, 1e-12);
  EXPECT_NEAR(o.instances[5].point({1, 0, 1}).x, 1.5, 1e-12);
  EXPECT_NEAR(o.instances[5].point({1, 0, 1}).z, 1.0, 1e-12);
  const std::string emissive = error(std::string("{") + kCamera + R"(,
    "materials": {"m": {"type": "emitter"}},
    "objects": [{"meso": {"tile": "quad.obj", "repeat": [1, 1]}, "material": "m"}]})");
  EXPECT_NE(emissive.find("objects[0].material: meso objects take surface materials only"), std::string::npos)
      << emissive;
}

TEST_F(SceneLoader, ObjMtlMaterialsBecomeSceneMaterials) {
  test::write_text(dir.path("two.mtl"), "newmtl red\nKd 0.9 0.1 0.1\nnewmtl lamp\nKd 0 0 0\nKe 5 4 3\n");
  test::write_text(dir.path("two.obj"),
                   "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl red\nf 1 2 3\nusemtl lamp\nf 2 4 3\n");
  const Scene s =
      parse_scene(std::string("{") + kCamera + R"(, "objects": [{"mesh": "two.obj"}]})", "s.json", dir.path(""));
  const SceneObject& o = s.objects[0];
  ASSERT_EQ(o.triangle_materials.size(), 2u);
  EXPECT_DOUBLE_EQ(s.materials[o.material_of(0)].bsdf.albedo.r, 0.9f);
  EXPECT_DOUBLE_EQ(s.materials[o.material_of(1)].emission.g, 4.0f);
}

// A glTF mesh (its buffer in a file beside it, an input of the scene) with a region per
// glTF material, its second uv set chosen by `uv_set`.
TEST_F(SceneLoader, AGltfMeshHasRegionsByItsMaterialsAndAChosenUvSet) {
  test::write_text(dir.path("two.gltf"), test::two_quads_gltf(dir.path("two.bin")));
  const std::string scene = std::string("{") + kCamera + R"(,
    "materials": {"a": {"type": "lambert"}, "b": {"type": "conductor"}},
    "objects": [{"name": "x", "mesh": "two.gltf", "uv_set": 1, "regions": {"cloth": "a", "tile": "b"}}]})";
  const SceneDescription described = describe_scene_text(scene, "s.json", dir.path(""));
  const auto listed = [&](const std::string& file) {
    return std::any_of(described.inputs.begin(), described.inputs.end(),
                       [&](const SceneInput& i) { return i.path == dir.path(file); });
  };
  EXPECT_TRUE(listed("two.gltf"));
  EXPECT_TRUE(listed("two.bin"));  // its buffer: a changed .bin is a changed scene
  const Scene s = build_scene(described);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[1].name, "x.b");
  const TriangleMesh& tile = s.objects[1].mesh;
  ASSERT_EQ(tile.vertex_count(), 4u);
  for (std::size_t v = 0; v < 4; ++v) {
    EXPECT_EQ(tile.position(v).y, 1.0);  // under its node's translation
    const float u = tile.uvs[2 * v], w = tile.uvs[2 * v + 1];
    EXPECT_TRUE(u == 0.25f || u == 0.75f) << u;  // the second set's, v = 1 - t
    EXPECT_TRUE(w == 0.5f || w == 0.0f) << w;
  }
  const std::string bad = error(std::string("{") + kCamera + R"(, "objects": [{"mesh": "two.gltf", "uv_set": 9}]})");
  EXPECT_NE(bad.find("s.json: objects[0].uv_set: expected a uv set index in [0, 7]"), std::string::npos) << bad;
}

// Material regions: each usemtl group's triangles become an object of the material given
// it, with its own copies of the vertices the groups share (two quads side by side sharing
// an edge: 4 + 4 vertices, not 6), normals from the whole mesh.
TEST_F(SceneLoader, RegionsSplitAnObjectIntoOneObjectPerMaterial) {
  test::write_text(dir.path("parts.mtl"), "newmtl left\nnewmtl right\nnewmtl extra\n");
  test::write_text(dir.path("parts.obj"),
                   "mtllib parts.mtl\nv 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 0 1\nv 1 0.5 1\nv 2 0 1\n"
                   "usemtl left\nf 1 4 5\nf 1 5 2\nusemtl right\nf 2 5 6\nf 2 6 3\n");
  const std::string materials = R"("materials": {"a": {"type": "lambert"}, "b": {"type": "conductor"}})";
  const Scene s = parse_scene(std::string("{") + kCamera + "," + materials + R"(,
    "objects": [{"name": "cloth", "mesh": "parts.obj", "regions": {"left": "a", "right": "b"}}]})",
                              "s.json", dir.path(""));
  ASSERT_EQ(s.objects.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const SceneObject& o = s.objects[i];
    EXPECT_EQ(o.name, i == 0 ? "cloth.a" : "cloth.b");
    EXPECT_EQ(s.materials[o.material].name, i == 0 ? "a" : "b");
    EXPECT_TRUE(o.triangle_materials.empty());
    EXPECT_EQ(o.mesh.triangle_count(), 2u);
    EXPECT_EQ(o.mesh.vertex_count(), 4u);
    EXPECT_TRUE(o.mesh.normals.empty());  // no bi-scale or plugin region: the mesh as it is
    for (std::size_t v = 0; v < 4; ++v) {  // the left part holds x <= 1, the right x >= 1
      EXPECT_TRUE(i == 0 ? o.mesh.position(v).x <= 1 : o.mesh.position(v).x >= 1);
    }
  }
  auto refused = [&](const std::string& object) {
    return error(std::string("{") + kCamera + "," + materials + R"(, "objects": [)" + object + "]}");
  };
  const std::string unmapped = refused(R"({"mesh": "parts.obj", "regions": {"left": "a"}})");
  EXPECT_NE(unmapped.find("s.json: objects[0].regions: the mesh's MTL material 'right' has no region"),
            std::string::npos)
      << unmapped;
  const std::string unknown = refused(R"({"mesh": "parts.obj", "regions": {"left": "a", "right": "b", "top": "a"}})");
  EXPECT_NE(unknown.find("objects[0].regions.top: the mesh has no MTL material of that name (it has 'left', 'right', "
                         "'extra')"),
            std::string::npos)
      << unknown;
  const std::string no_material = refused(R"({"mesh": "parts.obj", "regions": {"left": "a", "right": "c"}})");
  EXPECT_NE(no_material.find("objects[0].regions.right: expected the name of a material in 'materials'"),
            std::string::npos)
      << no_material;
  const std::string both = refused(R"({"mesh": "parts.obj", "material": "a", "regions": {"left": "a"}})");
  EXPECT_NE(both.find("objects[0].regions: give 'material' or 'regions', not both"), std::string::npos) << both;
  const std::string no_mtl = refused(R"({"mesh": "quad.obj", "regions": {"left": "a"}})");
  EXPECT_NE(no_mtl.find("objects[0].regions: the mesh brings no MTL materials"), std::string::npos) << no_mtl;
  const std::string clash = refused(
      R"({"name": "cloth", "mesh": "parts.obj", "regions": {"left": "a", "right": "b"}}, {"name": "cloth.a", "mesh": "quad.obj", "material": "a"})");
  EXPECT_NE(clash.find("objects[1].name: another object is named 'cloth.a' already"), std::string::npos) << clash;
}

// The list of every file the scene reads (what outputs are checked against and the report
// keys its steps on), each with the key that names it.
TEST_F(SceneLoader, ListsEveryFileItReadsWithItsKey) {
  test::write_text(dir.path("two.mtl"), "newmtl red\nKd 0.9 0.1 0.1\n");
  test::write_text(dir.path("two.obj"),
                   "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                   "usemtl red\nf 1/1 2/2 3/3\n");
  Image sky(8, 4), height(4, 4);
  write_image(sky, dir.path("sky.exr"));
  write_image(height, dir.path("height.exr"));
  test::write_text(dir.path("checks.json"), "{}");
  const Scene s = parse_scene(std::string("{") + kCamera + R"(,
    "environment": {"map": "sky.exr"},
    "materials": {"m": {"type": "lambert"},
                  "p": {"type": "plugin", "plugin": "x", "parameters": {"table": "checks.json", "name": "quad.obj2"}}},
    "objects": [{"mesh": "two.obj"},
                {"name": "d", "mesh": "quad.obj", "material": "p",
                 "displacement": {"height": "height.exr", "scale": 0.1, "subdivisions": 1}},
                {"name": "t", "meso": {"tile": "quad.obj", "repeat": [1, 1]}, "material": "m"}],
    "brt": {"transfer": "t.brt", "lighting": "l.brt"}})",
                              "s.json", dir.path(""));
  std::vector<std::pair<std::string, std::string>> found;
  for (const SceneInput& i : s.inputs) found.emplace_back(std::filesystem::path(i.path).filename().string(), i.key);
  const std::vector<std::pair<std::string, std::string>> expected = {{"s.json", ""},
                                                                     {"sky.exr", "environment.map"},
                                                                     {"checks.json", "materials.p.parameters.table"},
                                                                     {"two.obj", "objects[0].mesh"},
                                                                     {"two.mtl", "objects[0].mesh: MTL"},
                                                                     {"quad.obj", "objects[1].mesh"},
                                                                     {"height.exr", "objects[1].displacement.height"},
                                                                     {"quad.obj", "objects[2].meso.tile"}};
  EXPECT_EQ(found, expected);  // not the brt key's assets: --mode brt adds those, a transfer writes them
  EXPECT_EQ(input_paths(s.inputs).size(), expected.size());
}

TEST_F(SceneLoader, RefusesDuplicateObjectNamesAndNonFiniteObjNumbers) {
  const std::string twice = error(std::string("{") + kCamera + R"(, "materials": {"m": {"type": "lambert"}},
    "objects": [{"name": "a", "mesh": "quad.obj", "material": "m"}, {"name": "a", "mesh": "quad.obj", "material": "m"}]})");
  EXPECT_NE(twice.find("objects[1].name: another object is named 'a' already"), std::string::npos) << twice;
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "1x"}) {
    test::write_text(dir.path("bad.obj"), std::string("v 0 0 0\nv 1 0 0\nv 0 ") + bad + " 0\nf 1 2 3\n");
    const std::string e = test::error_of([&] { load_mesh(dir.path("bad.obj")); });
    EXPECT_NE(e.find("bad.obj:3: '" + std::string(bad) + "' in a 'v' line is not a finite number"), std::string::npos)
        << e;
  }
  test::write_text(dir.path("uv.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 nan\nf 1/1 2/1 3/1\n");
  const std::string uv = test::error_of([&] { load_mesh(dir.path("uv.obj")); });
  EXPECT_NE(uv.find("uv.obj:4: 'nan' in a 'vt' line"), std::string::npos) << uv;
}

TEST_F(SceneLoader, PlyAsciiAndBinaryGiveTheSameMesh) {
  const std::string header =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  test::write_text(dir.path("a.ply"), "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header;
  const float v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  binary.append(reinterpret_cast<const char*>(v), sizeof v);
  binary.push_back(4);
  const std::int32_t f[4] = {0, 1, 2, 3};
  binary.append(reinterpret_cast<const char*>(f), sizeof f);
  test::write_text(dir.path("b.ply"), binary);
  const TriangleMesh a = load_ply(dir.path("a.ply")), b = load_ply(dir.path("b.ply"));
  EXPECT_EQ(a.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_TRUE(a.normals.empty());  // none in the file: shaded flat
  test::write_text(dir.path("t.ply"), "ply\nformat binary_little_endian 1.0\n" + header + "abc");
  EXPECT_NE(test::error_of([&] { load_ply(dir.path("t.ply")); }).find("truncated"), std::string::npos);
  test::write_text(dir.path("i.ply"), "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n");
  EXPECT_NE(test::error_of([&] { load_ply(dir.path("i.ply")); }).find("refers to vertex 9"), std::string::npos);
  test::write_text(dir.path("h.ply"), "ply\nformat ascii 1.0\n" + header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 1e30\n");
  EXPECT_NE(test::error_of([&] { load_ply(dir.path("h.ply")); }).find("expected a whole number"), std::string::npos);
}

}  // namespace
}  // namespace brt
