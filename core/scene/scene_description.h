#pragma once
// A scene file described: parsed, validated key by key and its paths resolved, with nothing
// built yet (as pbrt-v4 keeps its parsed scene apart from the one it creates). It says
// which files the scene reads (`inputs`: what outputs are checked against before any work
// and what brt-report keys steps on) and what build_scene turns into geometry: meshes to
// read, displace and transform, tiles to mesh and instance, a map to load. Material assets
// are read here (they are checked against the scene's keys, and name the tile sources a
// ground truth rebuilds); meshes, level sets and images are read by the builder.
#include <optional>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace brt {

struct ObjectDescription {
  std::string key;   // "objects[2]": where in the file, for messages
  std::string name;  // unique in the scene
  std::string mesh;  // a mesh file (resolved); empty for a meso object
  int uv_set = 0;    // which of the mesh file's uv sets (glTF, FBX and COLLADA may have several)
  bool smooth_normals = false;
  Affine transform;
  bool has_transform = false;
  struct Displacement {
    std::string height;  // image (resolved)
    double scale = 0;
    int subdivisions = 4;
  };
  std::optional<Displacement> displacement;
  struct Meso {
    std::string tile, grid;  // a tile mesh or .vdb level set (resolved), its grid
    std::optional<std::pair<double, double>> period;
    int nx = 0, nz = 0;  // repeat
  };
  std::optional<Meso> meso;
  std::string material;  // a name of `materials`; empty: the OBJ's MTL materials
  // Material regions: an OBJ's MTL material names (its usemtl groups), each given a name of
  // `materials`; the object is built as one object per material (named "NAME.MATERIAL").
  std::vector<std::pair<std::string, std::string>> regions;
};

struct SceneDescription {
  std::string file, base_dir;
  std::vector<SceneInput> inputs;  // every file loading and rendering the scene reads
  Camera camera;
  std::string environment_map;  // resolved; empty: a constant colour
  Environment environment;      // its colour, rotation and scale (the map is the builder's)
  std::vector<Light> lights;
  std::vector<Material> materials;  // the file's materials (an OBJ's MTL ones are added by the builder)
  std::vector<ObjectDescription> objects;
  Integrator integrator;
  std::string brt_transfer, brt_lighting;  // the "brt" key (resolved; empty when absent)
};

// Reads and validates a scene file; throws brt::Error naming the file and key path for an
// unknown key, a wrong type or value, or a missing or unreadable referenced file.
SceneDescription describe_scene(const std::string& path);
SceneDescription describe_scene_text(const std::string& json_text, const std::string& file,
                                     const std::string& base_dir);

// Reads and builds what a description names; throws brt::Error naming the file and key
// path for what only the geometry shows (a vertex out of range, a bi_scale object without
// uvs, a tile size far from the object's).
Scene build_scene(const SceneDescription& description);

}  // namespace brt
