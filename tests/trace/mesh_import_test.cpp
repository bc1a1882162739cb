// Meshes from the formats people have, through Open Asset Import: a glTF written here by
// hand (its bytes known: positions under a node transform, normals, two uv sets, two
// materials) loads exactly; one scene exported by Assimp's own writers as glTF binary, FBX,
// COLLADA, STL and PLY loads back to the same triangles; broken files are refused naming them.
#include <gtest/gtest.h>

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/geometry/mesh_io.h"
#include "tests/support/error_of.h"
#include "tests/support/gltf_files.h"
#include "tests/support/mesh_files.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

// A triangle as its three corners' positions, uvs and normals, for comparing meshes whose
// vertex order differs.
using Corner = std::array<float, 8>;
std::vector<std::array<Corner, 3>> triangles_of(const TriangleMesh& m) {
  std::vector<std::array<Corner, 3>> out;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    std::array<Corner, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.indices[3 * t + c];
      for (int k = 0; k < 3; ++k) tri[c][k] = m.positions[3 * v + k];
      for (int k = 0; k < 2 && !m.uvs.empty(); ++k) tri[c][3 + k] = m.uvs[2 * v + k];
      for (int k = 0; k < 3 && !m.normals.empty(); ++k) tri[c][5 + k] = m.normals[3 * v + k];
    }
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());  // same winding, first corner least
    out.push_back(tri);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The hand-written file's triangles as it means them: the tile's corners under its node's
// transform, glTF's t as OBJ's v = 1 - t, from the uv set `uv`.
TriangleMesh as_the_file_says(const std::vector<float>& uv) {
  TriangleMesh expected;
  for (int mesh = 0; mesh < 2; ++mesh) {
    const float s = mesh ? 2.0f : 1.0f, lift = mesh ? 1.0f : 0.0f;
    for (int v = 0; v < 4; ++v) {
      expected.positions.insert(expected.positions.end(),
                                {s * test::kQuadPositions[3 * v], s * test::kQuadPositions[3 * v + 1] + lift,
                                 s * test::kQuadPositions[3 * v + 2]});
      expected.normals.insert(expected.normals.end(), {0, 1, 0});
      expected.uvs.insert(expected.uvs.end(), {uv[2 * v], 1 - uv[2 * v + 1]});
    }
    for (std::uint16_t i : test::kQuadIndices) expected.indices.push_back(std::uint32_t(4 * mesh + i));
  }
  return expected;
}

TEST(MeshImport, AHandWrittenGltfLoadsItsNodesUvSetsAndMaterialsExactly) {
  test::TempDir dir;
  test::write_text(dir.path("two.gltf"), test::two_quads_gltf());
  const LoadedMesh loaded = load_mesh(dir.path("two.gltf"));
  const TriangleMesh& m = loaded.mesh;
  ASSERT_EQ(m.vertex_count(), 8u);
  ASSERT_EQ(m.triangle_count(), 4u);
  ASSERT_EQ(m.material_names, (std::vector<std::string>{"cloth", "tile"}));
  EXPECT_EQ(loaded.mtl[0].diffuse.r, 0.5);  // glTF's base colour
  EXPECT_EQ(loaded.mtl[0].diffuse.b, 0.125);
  EXPECT_EQ(triangles_of(m), triangles_of(as_the_file_says(test::kQuadUv0)));
  // Each face keeps its material: two triangles each.
  ASSERT_EQ(m.triangle_materials.size(), 4u);
  EXPECT_EQ(std::count(m.triangle_materials.begin(), m.triangle_materials.end(), 1u), 2);
  for (std::size_t t = 0; t < 4; ++t)  // the tile's triangles are the lifted ones
    EXPECT_EQ(m.triangle_materials[t] == 1, m.positions[3 * m.indices[3 * t] + 1] == 1.0f);
  // The second uv set, on request; a third is refused naming the sets there are.
  EXPECT_EQ(triangles_of(load_mesh(dir.path("two.gltf"), 1).mesh), triangles_of(as_the_file_says(test::kQuadUv1)));
  const std::string third = test::error_of([&] { load_mesh(dir.path("two.gltf"), 2); });
  EXPECT_NE(third.find("two.gltf: no uv set 2 (its meshes share 2 uv sets: 0..1)"), std::string::npos) << third;
}

// One quad with uvs and normals and two materials, as an aiScene for Assimp's writers.
std::unique_ptr<aiScene> exported_scene() {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("root");
  scene->mNumMeshes = 2;
  scene->mMeshes = new aiMesh*[2];
  scene->mNumMaterials = 2;
  scene->mMaterials = new aiMaterial*[2];
  scene->mRootNode->mNumMeshes = 2;
  scene->mRootNode->mMeshes = new unsigned[2]{0, 1};
  for (unsigned k = 0; k < 2; ++k) {
    scene->mMaterials[k] = new aiMaterial;
    const aiString name(k ? "tile" : "cloth");
    scene->mMaterials[k]->AddProperty(&name, AI_MATKEY_NAME);
    aiMesh* m = scene->mMeshes[k] = new aiMesh;
    m->mMaterialIndex = k;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = 4;
    m->mVertices = new aiVector3D[4];
    m->mNormals = new aiVector3D[4];
    m->mTextureCoords[0] = new aiVector3D[4];
    m->mNumUVComponents[0] = 2;
    for (unsigned v = 0; v < 4; ++v) {
      m->mVertices[v] = aiVector3D(test::kQuadPositions[3 * v], test::kQuadPositions[3 * v + 1] + float(k),
                                   test::kQuadPositions[3 * v + 2]);
      m->mNormals[v] = aiVector3D(0, 1, 0);
      m->mTextureCoords[0][v] = aiVector3D(test::kQuadUv0[2 * v], test::kQuadUv0[2 * v + 1], 0);
    }
    m->mNumFaces = 2;
    m->mFaces = new aiFace[2];
    for (unsigned f = 0; f < 2; ++f) {
      m->mFaces[f].mNumIndices = 3;
      m->mFaces[f].mIndices =
          new unsigned[3]{test::kQuadIndices[3 * f], test::kQuadIndices[3 * f + 1], test::kQuadIndices[3 * f + 2]};
    }
  }
  return scene;
}

TEST(MeshImport, AssimpsOwnExportsLoadBackToTheSameTriangles) {
  test::TempDir dir;
  const std::unique_ptr<aiScene> scene = exported_scene();
  TriangleMesh expected;
  for (unsigned k = 0; k < 2; ++k) {
    for (unsigned v = 0; v < 4; ++v) {
      expected.positions.insert(
          expected.positions.end(),
          {test::kQuadPositions[3 * v], test::kQuadPositions[3 * v + 1] + float(k), test::kQuadPositions[3 * v + 2]});
      expected.normals.insert(expected.normals.end(), {0, 1, 0});
      expected.uvs.insert(expected.uvs.end(), {test::kQuadUv0[2 * v], test::kQuadUv0[2 * v + 1]});
    }
    for (std::uint16_t i : test::kQuadIndices) expected.indices.push_back(4 * k + i);
  }
  struct Format {
    const char* id;
    const char* file;
    bool uvs, materials;
  };
  for (const Format f : {Format{"glb2", "q.glb", true, true}, Format{"fbxa", "q.fbx", true, true},
                         Format{"collada", "q.dae", true, true}, Format{"stl", "q.stl", false, false},
                         Format{"ply", "q.ply", true, false}}) {
    SCOPED_TRACE(f.file);
    Assimp::Exporter exporter;
    ASSERT_EQ(exporter.Export(scene.get(), f.id, dir.path(f.file)), AI_SUCCESS) << exporter.GetErrorString();
    const LoadedMesh loaded = load_mesh(dir.path(f.file));
    TriangleMesh want = expected;
    if (!f.uvs) want.uvs.clear();
    TriangleMesh got = loaded.mesh;
    if (!f.uvs) got.uvs.clear();
    EXPECT_EQ(triangles_of(got), triangles_of(want));
    if (f.materials) {
      for (const char* name : {"cloth", "tile"})
        EXPECT_NE(std::find(got.material_names.begin(), got.material_names.end(), name), got.material_names.end())
            << name;
      EXPECT_EQ(got.triangle_materials.size(), 4u);
    }
  }
}

TEST(MeshImport, BrokenFilesAreRefusedNamingThem) {
  test::TempDir dir;
  test::write_text(dir.path("cut.glb"), "glTF\x02");
  const std::string cut = test::error_of([&] { load_mesh(dir.path("cut.glb")); });
  EXPECT_NE(cut.find("cut.glb: cannot read it: "), std::string::npos) << cut;
  nlohmann::json gltf = nlohmann::json::parse(test::two_quads_gltf());
  gltf["buffers"][0]["uri"] = "missing.bin";
  test::write_text(dir.path("away.gltf"), gltf.dump());
  EXPECT_EQ(gltf_buffer_files(dir.path("away.gltf")), std::vector<std::string>{dir.path("missing.bin")});
  const std::string away = test::error_of([&] { load_mesh(dir.path("away.gltf")); });
  EXPECT_NE(away.find("away.gltf: cannot read it: "), std::string::npos) << away;
  const std::string missing = test::error_of([&] { load_mesh(dir.path("nothing.fbx")); });
  EXPECT_NE(missing.find("nothing.fbx: no such file"), std::string::npos) << missing;
  const std::string unknown = test::error_of([&] { load_mesh(dir.path("x.3ds")); });
  EXPECT_NE(unknown.find("x.3ds: unknown mesh format (expected .obj, .ply, .gltf, .glb, .fbx, .stl or .dae)"),
            std::string::npos)
      << unknown;
  const std::string obj_set = test::error_of([&] { load_mesh(dir.path("x.obj"), 1); });
  EXPECT_NE(obj_set.find("x.obj: no uv set 1 (.obj files have one uv set: 0)"), std::string::npos) << obj_set;
}

}  // namespace
}  // namespace brt
