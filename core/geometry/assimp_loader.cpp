// glTF 2.0, FBX, STL and COLLADA through Open Asset Import: the file's meshes in world
// space (every node's transform applied), triangulated, points and lines dropped, corners
// with the same attributes one vertex, each face keeping its material's name.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "core/geometry/mesh_io.h"
#include "core/geometry/scene_file.h"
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

// What both readers check before anything is converted.
void check_uv_set(const aiScene& scene, int uv_set, const std::string& path) {
  const unsigned sets = shared_uv_sets(scene);
  if (uv_set > 0 && unsigned(uv_set) >= sets)
    throw Error(fmt::format("{}: no uv set {} (its meshes share {} uv set{}: 0{})", path, uv_set, sets,
                            sets == 1 ? "" : "s", sets > 1 ? fmt::format("..{}", sets - 1) : ""));
}

const aiScene* read(Assimp::Importer& importer, const std::string& path, unsigned extra_steps) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                  aiProcess_ValidateDataStructure | extra_steps);
  if (!scene) throw Error(fmt::format("{}: cannot read it: {}", path, importer.GetErrorString()));
  if (scene->mNumMeshes == 0) throw Error(path + ": no triangle meshes in it");
  return scene;
}

Vec3 point_of(const aiMatrix4x4& m, const aiVector3D& p) {
  const aiVector3D w = m * p;
  return {w.x, w.y, w.z};
}

Vec3 direction_of(const aiMatrix4x4& m, const aiVector3D& d) {
  const aiVector3D w = aiMatrix3x3(m) * d;
  return normalized(Vec3{w.x, w.y, w.z});
}

// Each node's world transform, by name (cameras and lights are found by their node's name).
void world_transforms(const aiNode* node, const aiMatrix4x4& parent, std::map<std::string, aiMatrix4x4>& out,
                      const std::function<void(const aiNode*, const aiMatrix4x4&)>& visit) {
  const aiMatrix4x4 world = parent * node->mTransformation;
  out.emplace(node->mName.C_Str(), world);
  visit(node, world);
  for (unsigned i = 0; i < node->mNumChildren; ++i) world_transforms(node->mChildren[i], world, out, visit);
}

// One mesh of the file under a node's world transform: normals by the inverse transpose.
TriangleMesh world_mesh(const aiMesh& m, const aiMatrix4x4& world, int uv_set) {
  TriangleMesh out;
  append(m, m.HasNormals(), m.HasTextureCoords(unsigned(uv_set)) ? uv_set : -1, out);
  out.triangle_materials.clear();
  aiMatrix3x3 normal_matrix(world);
  normal_matrix.Inverse().Transpose();
  for (std::size_t v = 0; v < out.vertex_count(); ++v) {
    const Vec3 p =
        point_of(world, aiVector3D(out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2]));
    out.positions[3 * v] = float(p.x), out.positions[3 * v + 1] = float(p.y), out.positions[3 * v + 2] = float(p.z);
    if (out.normals.empty()) continue;
    const aiVector3D n = normal_matrix * aiVector3D(out.normals[3 * v], out.normals[3 * v + 1], out.normals[3 * v + 2]);
    const Vec3 u = normalized(Vec3{n.x, n.y, n.z});
    out.normals[3 * v] = float(u.x), out.normals[3 * v + 1] = float(u.y), out.normals[3 * v + 2] = float(u.z);
  }
  // A mirroring transform turns the winding: keep the front side the file's.
  if (world.Determinant() < 0)
    for (std::size_t t = 0; t < out.triangle_count(); ++t) std::swap(out.indices[3 * t + 1], out.indices[3 * t + 2]);
  return out;
}

}  // namespace

LoadedMesh load_with_assimp(const std::string& path, int uv_set) {
  Assimp::Importer importer;
  const aiScene* scene = read(importer, path, aiProcess_PreTransformVertices);
  check_uv_set(*scene, uv_set, path);
  const unsigned sets = shared_uv_sets(*scene);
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

SceneFile read_scene_file(const std::string& path, int uv_set) {
  Assimp::Importer importer;
  const aiScene* scene = read(importer, path, 0);
  check_uv_set(*scene, uv_set, path);
  SceneFile out;
  std::map<unsigned, std::size_t> material_of_file;  // the file's material index: ours
  std::map<std::string, int> names;
  std::map<std::string, aiMatrix4x4> transforms;
  world_transforms(scene->mRootNode, aiMatrix4x4(), transforms, [&](const aiNode* node, const aiMatrix4x4& world) {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh& m = *scene->mMeshes[node->mMeshes[i]];
      SceneFileObject o;
      const std::string base = node->mName.length > 0 ? node->mName.C_Str() : "object";
      const int seen = ++names[base];
      o.name = seen == 1 ? base : fmt::format("{}.{}", base, seen);
      o.mesh = world_mesh(m, world, uv_set);
      if (o.mesh.triangle_count() == 0) continue;
      const auto [at, added] = material_of_file.emplace(m.mMaterialIndex, out.materials.size());
      if (added) out.materials.push_back(material_of(*scene->mMaterials[m.mMaterialIndex], m.mMaterialIndex));
      o.material = at->second;
      check_mesh(o.mesh, path + ": node '" + o.name + "'");
      out.objects.push_back(std::move(o));
    }
  });
  if (scene->mNumCameras > 0) {
    const aiCamera& c = *scene->mCameras[0];
    const auto t = transforms.find(c.mName.C_Str());
    const aiMatrix4x4 world = t == transforms.end() ? aiMatrix4x4() : t->second;
    // Open Asset Import 5.2's glTF reader copies the camera node's translation into the
    // camera's own position (which the node's transform then moves again) and gives the
    // horizontal angle as yfov times the aspect; its other readers give the position in
    // the node's frame and the whole horizontal angle.
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    const bool gltf = ext == ".gltf" || ext == ".glb";
    const aiVector3D local = gltf ? aiVector3D(0, 0, 0) : c.mPosition;
    SceneFileCamera cam{point_of(world, local), direction_of(world, c.mLookAt), direction_of(world, c.mUp)};
    cam.aspect = c.mAspect;
    const double aspect = c.mAspect > 0 ? c.mAspect : 1,
                 radians = gltf ? c.mHorizontalFOV / aspect : 2 * std::atan(std::tan(c.mHorizontalFOV / 2.0) / aspect);
    cam.vertical_fov = radians * 180 / 3.14159265358979323846;
    out.camera = cam;
  }
  for (unsigned i = 0; i < scene->mNumLights; ++i) {
    const aiLight& l = *scene->mLights[i];
    const auto t = transforms.find(l.mName.C_Str());
    const aiMatrix4x4 world = t == transforms.end() ? aiMatrix4x4() : t->second;
    const Rgb colour{l.mColorDiffuse.r, l.mColorDiffuse.g, l.mColorDiffuse.b};
    if (l.mType == aiLightSource_DIRECTIONAL)
      out.lights.push_back({true, -1.0 * direction_of(world, l.mDirection), colour});
    else if (l.mType == aiLightSource_POINT)
      out.lights.push_back({false, point_of(world, l.mPosition), colour});
    else
      ++out.lights_left_out;
  }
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
