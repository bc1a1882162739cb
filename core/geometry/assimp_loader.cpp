// glTF 2.0, FBX, STL and COLLADA through Open Asset Import: the file's meshes in world
// space (every node's transform applied), triangulated, points and lines dropped, corners
// with the same attributes one vertex, each face keeping its material's name.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "core/geometry/mesh_io.h"
#include "core/util/error.h"

namespace brt {
namespace {

Rgb colour_of(const aiMaterial& m, const char* key, unsigned type, unsigned index, Rgb otherwise) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return otherwise;
  return {c.r, c.g, c.b};
}

MtlMaterial material_of(const aiMaterial& m, unsigned index) {
  MtlMaterial out;
  const aiString name = m.GetName();
  out.name = name.length > 0 ? name.C_Str() : fmt::format("material_{}", index);
  // glTF's base colour, else the classic diffuse colour.
  out.diffuse = colour_of(m, AI_MATKEY_BASE_COLOR, colour_of(m, AI_MATKEY_COLOR_DIFFUSE, out.diffuse));
  out.emission = colour_of(m, AI_MATKEY_COLOR_EMISSIVE, out.emission);
  return out;
}

// How many uv sets every mesh of the scene has (the sets all of them share).
unsigned shared_uv_sets(const aiScene& scene) {
  unsigned sets = AI_MAX_NUMBER_OF_TEXTURECOORDS;
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) sets = std::min(sets, scene.mMeshes[i]->GetNumUVChannels());
  return sets;
}

void append(const aiMesh& m, bool normals, int uv_set, TriangleMesh& out) {
  const std::uint32_t first = static_cast<std::uint32_t>(out.vertex_count());
  for (unsigned v = 0; v < m.mNumVertices; ++v) {
    out.positions.insert(out.positions.end(), {m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z});
    if (normals) out.normals.insert(out.normals.end(), {m.mNormals[v].x, m.mNormals[v].y, m.mNormals[v].z});
    if (uv_set >= 0) {
      const aiVector3D& t = m.mTextureCoords[uv_set][v];
      out.uvs.insert(out.uvs.end(), {t.x, t.y});
    }
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;  // (points and lines were sorted out; a degenerate face)
    out.indices.insert(out.indices.end(),
                       {first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
    out.triangle_materials.push_back(m.mMaterialIndex);
  }
}

}  // namespace

LoadedMesh load_with_assimp(const std::string& path, int uv_set) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                                  aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (!scene) throw Error(fmt::format("{}: cannot read it: {}", path, importer.GetErrorString()));
  if (scene->mNumMeshes == 0) throw Error(path + ": no triangle meshes in it");
  const unsigned sets = shared_uv_sets(*scene);
  if (uv_set > 0 && unsigned(uv_set) >= sets)
    throw Error(fmt::format("{}: no uv set {} (its meshes share {} uv set{}: 0{})", path, uv_set, sets,
                            sets == 1 ? "" : "s", sets > 1 ? fmt::format("..{}", sets - 1) : ""));
  bool normals = true;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) normals = normals && scene->mMeshes[i]->HasNormals();
  LoadedMesh out;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    append(*scene->mMeshes[i], normals, sets > 0 ? uv_set : -1, out.mesh);
  // The materials the faces use, in the file's order (importers add a default one some
  // files never use).
  std::vector<std::uint32_t> renumbered(scene->mNumMaterials, 0);
  std::vector<bool> used(scene->mNumMaterials, false);
  for (const std::uint32_t m : out.mesh.triangle_materials) used[m] = true;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    if (!used[i]) continue;
    renumbered[i] = static_cast<std::uint32_t>(out.mtl.size());
    out.mtl.push_back(material_of(*scene->mMaterials[i], i));
    out.mesh.material_names.push_back(out.mtl.back().name);
  }
  for (std::uint32_t& m : out.mesh.triangle_materials) m = renumbered[m];
  if (out.mesh.material_names.size() <= 1) out.mesh.triangle_materials.clear();  // one material for the mesh
  check_mesh(out.mesh, path);
  return out;
}

std::vector<std::string> gltf_buffer_files(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json gltf = nlohmann::json::parse(in, nullptr, false);
  std::vector<std::string> out;
  if (gltf.is_discarded() || !gltf.is_object()) return out;  // the importer names what is wrong
  for (const char* list : {"buffers", "images"}) {
    const auto it = gltf.find(list);
    if (it == gltf.end() || !it->is_array()) continue;
    for (const nlohmann::json& item : *it) {
      const auto uri = item.find("uri");
      if (uri == item.end() || !uri->is_string() || uri->get<std::string>().rfind("data:", 0) == 0) continue;
      out.push_back((std::filesystem::path(path).parent_path() / uri->get<std::string>()).string());
    }
  }
  return out;
}

}  // namespace brt
