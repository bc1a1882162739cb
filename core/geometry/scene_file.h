#pragma once
// A whole scene file of another tool (glTF 2.0, FBX, COLLADA; through Open Asset Import),
// for brt-compress import-scene: each node's meshes in world space (the nodes' transforms
// applied), the materials they use, the first camera and the point and directional lights.
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/mesh_io.h"

namespace brt {

struct SceneFileObject {
  std::string name;      // the node's (unique in the file: repeated names get .2, .3, ...)
  TriangleMesh mesh;     // world space, one material
  std::size_t material;  // into SceneFile::materials
};

struct SceneFileCamera {
  Vec3 eye, direction, up;  // world space; direction and up unit
  double vertical_fov = 0;  // degrees
  double aspect = 0;        // width / height; 0: not given
};

struct SceneFileLight {
  bool directional = false;
  Vec3 vector;  // directional: towards the light (unit); point: its position
  Rgb colour;   // the file's colour times its intensity (irradiance, or intensity per steradian)
};

struct SceneFile {
  std::vector<SceneFileObject> objects;
  std::vector<MtlMaterial> materials;  // the ones objects use
  std::optional<SceneFileCamera> camera;
  std::vector<SceneFileLight> lights;
  std::size_t lights_left_out = 0;  // spot and area lights
};

// Throws brt::Error naming the file when it cannot be read, has no triangles, or lacks uv
// set `uv_set` (see load_with_assimp).
SceneFile read_scene_file(const std::string& path, int uv_set);

}  // namespace brt
