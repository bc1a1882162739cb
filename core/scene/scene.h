#pragma once
// A built scene: what the JSON file describes (core/scene/scene_description.h), with meshes
// read, displaced, transformed to world space, instanced and checked. The file format is
// documented in schemas/scene.schema.json and the README; scene_description.cpp is the
// only place that reads it, scene_builder.cpp the only place that builds it.
#include <memory>
#include <string>
#include <vector>

#include "core/asset/material_asset.h"
#include "core/geometry/affine.h"
#include "core/geometry/triangle_mesh.h"
#include "core/image/image.h"
#include "core/trace/bsdf.h"

namespace brt {

struct Camera {
  Vec3 eye{0, 0, 5}, look_at{0, 0, 0}, up{0, 1, 0};
  double fov_degrees = 40;  // vertical
  int width = 512, height = 512;
};

struct Environment {
  std::shared_ptr<const Image> map;  // lat-long, +Y up (core/sphere/latlong.h); null: constant
  std::string map_path;              // the map's file (resolved), when there is one
  Rgb color{};                       // used when map is null
  double rotation_degrees = 0;       // about +Y
  double scale = 1;
};

struct Light {
  enum class Type { directional, point };
  Type type = Type::point;
  Vec3 vector;  // directional: unit direction towards the light; point: position
  Rgb value;    // directional: irradiance on a perpendicular surface; point: intensity (W/sr)
};

// A meso-structure material over an object (docs/design.md, "Bi-scale radiance transfer"):
// rendered by --mode ground-truth as its tile's real geometry (renderer/bi_scale).
struct BiScaleMaterial {
  std::string asset;  // the material asset (.brt) from brt-compress material
  std::shared_ptr<const MaterialAsset> material;
  double tile_size = 0;  // world length of one tile
};

struct Material {
  enum class Kind { surface, emitter, plugin, bi_scale };
  std::string name;
  Kind kind = Kind::surface;
  Bsdf bsdf;
  Rgb emission{};               // radiance leaving the front side (counter-clockwise winding), added to reflection
  std::string plugin;           // plugin materials: the plugin's name
  std::string parameters_json;  // and its "parameters" object as JSON text
  BiScaleMaterial bi_scale;     // bi_scale materials
};

struct SceneObject {
  std::string name;
  TriangleMesh mesh;  // world space (plain objects) or the tile's own space (meso objects)
  // One material for the whole object, or one per triangle (OBJ with several MTL materials).
  std::vector<std::uint32_t> triangle_materials;
  std::uint32_t material = 0;
  // Meso objects: the tile mesh is instanced once per transform (tile to world).
  std::vector<Affine> instances;
  bool is_instanced() const { return !instances.empty(); }
  std::uint32_t material_of(std::size_t triangle) const {
    return triangle_materials.empty() ? material : triangle_materials[triangle];
  }
  // Whether any triangle's material emits (`materials`: the scene's).
  bool emits(const std::vector<Material>& materials) const {
    if (triangle_materials.empty()) return max_component(materials[material].emission) > 0;
    for (const std::uint32_t m : triangle_materials)
      if (max_component(materials[m].emission) > 0) return true;
    return false;
  }
};

// A plain, non-emitting Lambert material on a whole mesh object: what takes part in a
// transfer as a flat rank-1 material, and what BRT mode then shades from it.
inline bool is_flat_lambert(const Material& m, const SceneObject& o) {
  return m.kind == Material::Kind::surface && m.bsdf.type == Bsdf::Type::lambert && max_component(m.emission) == 0 &&
         o.triangle_materials.empty() && !o.is_instanced();
}

struct Integrator {
  int max_depth = 8;  // path vertices whose emission is counted
  int rr_depth = 4;   // Russian roulette from this vertex on
};

// A file the scene reads, and the key that names it ("objects[0].mesh"; "" for the scene
// file itself; "materials.x.asset: tile source" for what an asset records).
struct SceneInput {
  std::string path;
  std::string key;
};

struct Scene {
  std::string file, base_dir;
  // Every file loading and rendering the scene reads, in the order the loader met them:
  // what outputs are checked against (no command overwrites a file its scene reads) and
  // what brt-report keys a step on. The "brt" key's assets are not in it: they are read
  // only by --mode brt, which adds them itself, and are what a transfer writes.
  std::vector<SceneInput> inputs;
  // The "brt" key: this scene's transfer and lighting assets for brt-render --mode brt
  // (resolved paths; empty when the scene names none).
  std::string brt_transfer, brt_lighting;
  Camera camera;
  Environment environment;
  std::vector<Light> lights;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  Integrator integrator;
};

// The paths of a list of scene inputs.
std::vector<std::string> input_paths(const std::vector<SceneInput>& inputs);

// Describes and builds a scene file (describe_scene, then build_scene). Throws brt::Error
// naming the file and key path for an unknown key, a wrong type or value, or a missing or
// unreadable referenced file.
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& json_text, const std::string& file, const std::string& base_dir);

}  // namespace brt
