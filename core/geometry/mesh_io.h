#pragma once
// Loading triangle meshes: Wavefront OBJ with its MTL materials (through tinyobjloader),
// PLY (ASCII and binary little/big endian, read here), and glTF 2.0 (.gltf, .glb), FBX,
// STL and COLLADA (.dae) through Open Asset Import.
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

// By extension (case-insensitive): .obj, .ply, or one of Open Asset Import's (.gltf, .glb,
// .fbx, .stl, .dae). Polygons are triangulated; meshes without normals keep none (they
// shade flat). uv_set: which of the file's uv sets becomes the mesh's uvs (OBJ and PLY have
// one, 0). Throws brt::Error naming the file (and the line or element where the format has
// them) on malformed input, a number that is not finite included.
LoadedMesh load_mesh(const std::string& path, int uv_set = 0);
// The extensions load_mesh reads, for messages: ".obj, .ply, ...".
const char* mesh_extensions();

LoadedMesh load_obj(const std::string& path);
// The MTL files an OBJ names (its mtllib lines, resolved from its folder), without reading
// the rest: what a scene description lists as inputs before any mesh is read.
std::vector<std::string> obj_material_libraries(const std::string& path);
TriangleMesh load_ply(const std::string& path);
// A file of Open Asset Import's formats: its meshes in world space (the nodes' transforms
// applied), one mesh with each face's material (named as the file names it; glTF's base
// colour or the diffuse colour, and the emissive colour, as its MtlMaterial). glTF's uvs
// come as OBJ's (v up: glTF's t is 1 - v).
LoadedMesh load_with_assimp(const std::string& path, int uv_set);
// The files a .gltf refers to (its buffers and images that are not data: URIs), resolved
// from its folder: what a scene description lists as inputs.
std::vector<std::string> gltf_buffer_files(const std::string& path);

}  // namespace brt
