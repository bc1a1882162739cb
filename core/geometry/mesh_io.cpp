// Which loader reads a mesh file: by its extension.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/geometry/mesh_io.h"
#include "core/util/error.h"

namespace brt {

const char* mesh_extensions() { return ".obj, .ply, .gltf, .glb, .fbx, .stl or .dae"; }

LoadedMesh load_mesh(const std::string& path, int uv_set) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".gltf" || ext == ".glb" || ext == ".fbx" || ext == ".stl" || ext == ".dae")
    return load_with_assimp(path, uv_set);
  if (ext != ".obj" && ext != ".ply")
    throw Error(fmt::format("{}: unknown mesh format (expected {})", path, mesh_extensions()));
  if (uv_set != 0) throw Error(fmt::format("{}: no uv set {} ({} files have one uv set: 0)", path, uv_set, ext));
  if (ext == ".obj") return load_obj(path);
  return {load_ply(path), {}};
}

}  // namespace brt
