#pragma once
// Loading triangle meshes: Wavefront OBJ with its MTL materials (through tinyobjloader)
// and PLY (ASCII and binary little/big endian, written here: Debian has no PLY library).
#include <string>
#include <vector>

#include "core/geometry/triangle_mesh.h"

namespace brt {

// What an MTL file says about a material (the parts the renderer uses).
struct MtlMaterial {
  std::string name;
  Rgb diffuse{0.8, 0.8, 0.8};  // Kd
  Rgb emission{};              // Ke
};

struct LoadedMesh {
  TriangleMesh mesh;
  std::vector<MtlMaterial> mtl;  // parallel to mesh.material_names (empty for PLY)
};

// By extension (.obj or .ply, case-insensitive). Polygons are fan-triangulated; meshes
// without normals keep none (they shade flat). Throws brt::Error naming the file and line
// or element on malformed input, a number that is not finite included.
LoadedMesh load_mesh(const std::string& path);

LoadedMesh load_obj(const std::string& path);
// The MTL files an OBJ names (its mtllib lines, resolved from its folder), without reading
// the rest: what a scene description lists as inputs before any mesh is read.
std::vector<std::string> obj_material_libraries(const std::string& path);
TriangleMesh load_ply(const std::string& path);

}  // namespace brt
