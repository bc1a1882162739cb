// OBJ through tinyobjloader: corners with the same (position, normal, uv) triple become one
// vertex, faces keep their MTL material.
#include <tiny_obj_loader.h>

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/geometry/mesh_io.h"
#include "core/util/error.h"

namespace brt {
namespace {

// tinyobjloader reads a coordinate it cannot parse ("nan", "inf", "1e999", "abc") as 0 and
// says nothing, so a broken file would load as a mesh with vertices at the origin. Every
// number of the v, vn and vt lines is checked here first, naming the line.
void check_obj_numbers(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line, keyword, token;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    if (!(words >> keyword)) continue;
    if (keyword != "v" && keyword != "vn" && keyword != "vt") continue;
    while (words >> token) {
      errno = 0;
      char* end = nullptr;
      const double value = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size() || !std::isfinite(value) || errno == ERANGE || std::fabs(value) > 3.4e38)
        throw Error(fmt::format("{}:{}: '{}' in a '{}' line is not a finite number", path, number, token, keyword));
    }
  }
}

}  // namespace

std::vector<std::string> obj_material_libraries(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string line, keyword, token;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    if (!(words >> keyword) || keyword != "mtllib") continue;
    while (words >> token) out.push_back((std::filesystem::path(path).parent_path() / token).string());
  }
  return out;
}

LoadedMesh load_obj(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  check_obj_numbers(path);
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  config.mtl_search_path = std::filesystem::path(path).parent_path().string();
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) throw Error(path + ": cannot parse OBJ: " + reader.Error());
  const tinyobj::attrib_t& attrib = reader.GetAttrib();

  LoadedMesh out;
  for (const tinyobj::material_t& m : reader.GetMaterials()) {
    out.mesh.material_names.push_back(m.name);
    out.mtl.push_back(
        {m.name, {m.diffuse[0], m.diffuse[1], m.diffuse[2]}, {m.emission[0], m.emission[1], m.emission[2]}});
  }
  bool any_default_material = false;
  const std::uint32_t default_material = static_cast<std::uint32_t>(out.mtl.size());

  std::map<std::tuple<int, int, int>, std::uint32_t> vertex_of;
  bool has_normals = true, has_uvs = true;
  std::vector<std::tuple<int, int, int>> corners;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const int n = shape.mesh.num_face_vertices[f];
      if (n != 3) throw Error(path + ": face " + std::to_string(f) + " of '" + shape.name + "' is not a triangle");
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t idx = shape.mesh.indices[offset + k];
        has_normals = has_normals && idx.normal_index >= 0;
        has_uvs = has_uvs && idx.texcoord_index >= 0;
        const auto key = std::make_tuple(idx.vertex_index, idx.normal_index, idx.texcoord_index);
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(corners.size()));
        if (inserted) corners.push_back(key);
        out.mesh.indices.push_back(it->second);
      }
      const int material = shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f];
      any_default_material = any_default_material || material < 0;
      out.mesh.triangle_materials.push_back(material < 0 ? default_material : static_cast<std::uint32_t>(material));
      offset += 3;
    }
  }
  // tinyobjloader passes indices through unchecked: a face naming the 99th normal of a file
  // with 3 would read out of bounds.
  auto check_index = [&](int index, std::size_t values, std::size_t per_item, const char* what) {
    if (index < 0 || per_item * static_cast<std::size_t>(index) + per_item > values)
      throw Error(
          fmt::format("{}: a face refers to {} {}, but the file has {}", path, what, index + 1, values / per_item));
  };
  for (const auto& [v, n, t] : corners) {
    check_index(v, attrib.vertices.size(), 3, "vertex");
    if (has_normals) check_index(n, attrib.normals.size(), 3, "normal");
    if (has_uvs) check_index(t, attrib.texcoords.size(), 2, "texture coordinate");
    for (int c = 0; c < 3; ++c) out.mesh.positions.push_back(attrib.vertices[3 * v + c]);
    if (has_normals)
      for (int c = 0; c < 3; ++c) out.mesh.normals.push_back(attrib.normals[3 * n + c]);
    if (has_uvs)
      for (int c = 0; c < 2; ++c) out.mesh.uvs.push_back(attrib.texcoords[2 * t + c]);
  }
  if (out.mtl.empty()) {  // no MTL: the scene must name the material
    out.mesh.triangle_materials.clear();
  } else if (any_default_material) {  // faces before the first usemtl get MTL defaults
    out.mesh.material_names.push_back("");
    out.mtl.push_back({});
  }
  if (out.mtl.size() == 1) out.mesh.triangle_materials.clear();  // one material: no table
  check_mesh(out.mesh, path);
  return out;
}

}  // namespace brt
