// Scene file → Scene. Every key is read through JsonFields, so unknown keys, wrong types
// and missing files are errors naming the file and key path.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/asset/atomic_file.h"
#include "core/asset/material_asset.h"
#include "core/geometry/displacement.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/vdb_mesh.h"
#include "core/image/environment_map.h"
#include "core/image/image_io.h"
#include "core/json/json_fields.h"
#include "core/util/error.h"
#include "renderer/scene/scene.h"

namespace brt {
namespace {

namespace fs = std::filesystem;

// A path from the scene file, relative to the scene's folder.
std::string resolve_path(JsonFields& f, const std::string& key, const std::string& base_dir) {
  const std::string value = f.string(key);
  return (fs::path(value).is_absolute() ? fs::path(value) : fs::path(base_dir) / value).string();
}

// The same, for a file that must exist.
std::string resolve(JsonFields& f, const std::string& key, const std::string& base_dir) {
  const std::string p = resolve_path(f, key, base_dir);
  if (!fs::exists(p)) f.fail(key, "no such file '" + p + "'");
  return p;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool within_extent(Vec3 p) {
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate;
}

Camera read_camera(JsonFields f) {
  Camera c;
  c.eye = f.vec3("eye");
  c.look_at = f.vec3("look_at");
  c.up = f.vec3("up", c.up);
  c.fov_degrees = f.number("fov", c.fov_degrees);
  if (c.fov_degrees <= 0 || c.fov_degrees >= 180) f.fail("fov", "expected degrees in (0, 180)");
  if (f.has("resolution")) f.int_pair("resolution", c.width, c.height);
  if (c.width > 32768 || c.height > 32768 || static_cast<long long>(c.width) * c.height > (1LL << 28))
    f.fail("resolution", "expected at most 32768 pixels per side and 2^28 pixels in all");
  if (!within_extent(c.eye)) f.fail("eye", "expected coordinates within +-1e15");
  if (!within_extent(c.look_at)) f.fail("look_at", "expected coordinates within +-1e15");
  const Vec3 view = c.look_at - c.eye;
  // The basis is built from normalised vectors: a zero, tiny or denormal 'up', or one along
  // the view, has no well-defined right vector.
  if (!(length(view) > 1e-12 * std::max(1.0, length(c.eye)))) f.fail("look_at", "must differ from eye");
  if (!(length(c.up) > 1e-30)) f.fail("up", "expected a non-zero vector");
  if (!(length(cross(normalized(view), normalized(c.up))) > 1e-6))
    f.fail("up", "must not be parallel to the viewing direction");
  f.finish();
  return c;
}

// Records the file at `key` of `f` as an input of the scene.
void add_input(Scene& scene, const JsonFields& f, const std::string& key, const std::string& path,
               const std::string& what = "") {
  scene.inputs.push_back({path, f.path_of(key) + what});
}

Environment read_environment(JsonFields f, Scene& scene) {
  const std::string& base_dir = scene.base_dir;
  Environment e;
  if (f.has("map") == f.has("color")) f.fail("map", "give exactly one of 'map' (lat-long image) and 'color'");
  if (f.has("map")) {
    const std::string path = resolve(f, "map", base_dir);
    add_input(scene, f, "map", path);
    e.map_path = path;
    e.map = std::make_shared<const Image>(load_environment_map(path).image);
  } else {
    e.color = f.rgb("color", {});
  }
  e.rotation_degrees = f.number("rotation", 0);
  e.scale = f.number("scale", 1);
  if (e.scale < 0) f.fail("scale", "expected a non-negative number");
  f.finish();
  return e;
}

Light read_light(JsonFields f) {
  Light l;
  const std::string type = f.string("type");
  if (type == "directional") {
    l.type = Light::Type::directional;
    const Vec3 d = f.vec3("direction");
    if (length(d) == 0) f.fail("direction", "must not be zero");
    l.vector = normalized(d);
    l.value = f.rgb("irradiance", {1, 1, 1});
  } else if (type == "point") {
    l.type = Light::Type::point;
    l.vector = f.vec3("position");
    l.value = f.rgb("intensity", {1, 1, 1});
  } else {
    f.fail("type", "expected 'directional' or 'point', got '" + type + "'");
  }
  f.finish();
  return l;
}

double roughness_of(JsonFields& f) {
  const double r = f.number("roughness", 0.2);
  if (r <= 0 || r > 1) f.fail("roughness", "expected a GGX alpha in (0, 1]");
  return r;
}

void check_albedo(JsonFields& f, const char* key, Rgb c) {
  if (c.r > 1 || c.g > 1 || c.b > 1) f.fail(key, "expected values in [0, 1]");
}

// The files a plugin's parameters name: every string value that is an existing file,
// relative to the scene's folder (the host cannot know which keys a plugin reads as paths).
void add_plugin_inputs(Scene& scene, const JsonFields& f, const nlohmann::json& parameters) {
  for (auto it = parameters.begin(); it != parameters.end(); ++it) {
    if (!it->is_string()) continue;
    const fs::path p(it->get<std::string>());
    const fs::path full = p.is_absolute() ? p : fs::path(scene.base_dir) / p;
    std::error_code ec;
    if (!p.empty() && fs::is_regular_file(full, ec)) add_input(scene, f, "parameters", full.string(), "." + it.key());
  }
}

// What a bi-scale material's asset records of its tile's geometry: the ground truth reads it.
void add_tile_source_input(Scene& scene, const JsonFields& f, const std::string& asset, const TileSource& tile) {
  if (tile.path.empty() || (tile.kind != TileSource::Kind::level_set && tile.kind != TileSource::Kind::height_field))
    return;
  const fs::path p(tile.path);
  add_input(scene, f, "asset", (p.is_absolute() ? p : fs::path(asset).parent_path() / p).string(), ": tile source");
}

Material read_material(JsonFields f, const std::string& name, Scene& scene) {
  const std::string& base_dir = scene.base_dir;
  Material m;
  m.name = name;
  const std::string type = f.string("type");
  if (type == "lambert" || type == "coated") {
    m.bsdf.type = type == "lambert" ? Bsdf::Type::lambert : Bsdf::Type::coated;
    m.bsdf.albedo = f.rgb("albedo", m.bsdf.albedo);
    check_albedo(f, "albedo", m.bsdf.albedo);
    if (type == "coated") {
      m.bsdf.roughness = roughness_of(f);
      m.bsdf.ior = f.number("ior", 1.5);
      if (m.bsdf.ior < 1 || m.bsdf.ior > 4) f.fail("ior", "expected an index of refraction in [1, 4]");
    }
  } else if (type == "conductor") {
    m.bsdf.type = Bsdf::Type::conductor;
    m.bsdf.specular = f.rgb("specular", {0.95, 0.93, 0.88});
    check_albedo(f, "specular", m.bsdf.specular);
    m.bsdf.roughness = roughness_of(f);
  } else if (type == "emitter") {
    m.kind = Material::Kind::emitter;
    m.bsdf.albedo = {};
    m.emission = f.rgb("radiance", {1, 1, 1});
  } else if (type == "plugin") {
    m.kind = Material::Kind::plugin;
    m.plugin = f.string("plugin");
    if (f.has("parameters")) {
      const nlohmann::json& p = f.raw("parameters");
      if (!p.is_object()) f.fail("parameters", "expected an object");
      m.parameters_json = p.dump();
      add_plugin_inputs(scene, f, p);
    } else {
      m.parameters_json = "{}";
    }
  } else if (type == "bi_scale") {
    m.kind = Material::Kind::bi_scale;
    m.bi_scale.asset = resolve(f, "asset", base_dir);
    add_input(scene, f, "asset", m.bi_scale.asset);
    m.bi_scale.tile_size = f.number("tile_size");
    if (!(m.bi_scale.tile_size > 0)) f.fail("tile_size", "expected a positive world length (one tile)");
    try {
      m.bi_scale.material = std::make_shared<const MaterialAsset>(read_material_asset(m.bi_scale.asset));
    } catch (const Error& e) {
      f.fail("asset", e.what());
    }
    add_tile_source_input(scene, f, m.bi_scale.asset, m.bi_scale.material->tile);
  } else {
    f.fail("type", "expected 'lambert', 'conductor', 'coated', 'emitter', 'plugin' or 'bi_scale', got '" + type + "'");
  }
  if (m.kind == Material::Kind::surface) m.emission = f.rgb("emission", {});
  f.finish();
  return m;
}

Affine read_transform(JsonFields f) {
  Vec3 s{1, 1, 1};
  if (f.has("scale")) {
    if (f.raw("scale").is_number()) {
      const double k = f.number("scale");
      s = {k, k, k};
    } else {
      s = f.vec3("scale");
    }
    if (s.x == 0 || s.y == 0 || s.z == 0) f.fail("scale", "must not be zero");
  }
  const Vec3 r = f.vec3("rotate", {});
  const Vec3 t = f.vec3("translate", {});
  f.finish();
  const Affine rotate =
      compose(rotation_about({0, 0, 1}, r.z), compose(rotation_about({0, 1, 0}, r.y), rotation_about({1, 0, 0}, r.x)));
  return compose(translation(t), compose(rotate, scaling(s)));
}

void transform_mesh(TriangleMesh& mesh, const Affine& a) {
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 p = a.point(mesh.position(v));
    mesh.positions[3 * v] = static_cast<float>(p.x);
    mesh.positions[3 * v + 1] = static_cast<float>(p.y);
    mesh.positions[3 * v + 2] = static_cast<float>(p.z);
    if (mesh.normals.empty()) continue;
    const Vec3 n = normalized(a.normal(mesh.normal(v)));
    mesh.normals[3 * v] = static_cast<float>(n.x);
    mesh.normals[3 * v + 1] = static_cast<float>(n.y);
    mesh.normals[3 * v + 2] = static_cast<float>(n.z);
  }
}

class SceneReader {
 public:
  SceneReader(Scene& scene) : scene_(scene) {}

  void read_materials(JsonFields& f) {
    const nlohmann::json& all = f.raw("materials");
    if (!all.is_object()) f.fail("materials", "expected an object of named materials");
    JsonFields materials(all, scene_.file, "materials");
    for (auto it = all.begin(); it != all.end(); ++it) {
      material_index_[it.key()] = static_cast<std::uint32_t>(scene_.materials.size());
      scene_.materials.push_back(read_material(materials.object(it.key()), it.key(), scene_));
    }
  }

  void read_object(JsonFields f, std::size_t index) {
    SceneObject object;
    object.name = f.string("name", "objects[" + std::to_string(index) + "]");
    // Transfers and plugins find an object's data by its name.
    if (!object_names_.insert(object.name).second)
      f.fail("name", "another object is named '" + object.name + "' already: object names must be unique");
    const Affine transform = f.has("transform") ? read_transform(f.object("transform")) : Affine{};
    if (f.has("mesh") == f.has("meso")) f.fail("mesh", "give exactly one of 'mesh' and 'meso'");
    std::vector<MtlMaterial> mtl;
    double uv_scale = 1;
    if (f.has("mesh")) {
      const std::string path = resolve(f, "mesh", scene_.base_dir);
      add_input(scene_, f, "mesh", path);
      LoadedMesh loaded = load_mesh(path);
      for (const std::string& file : loaded.files) add_input(scene_, f, "mesh", file, ": MTL");
      object.mesh = std::move(loaded.mesh);
      mtl = std::move(loaded.mtl);
      if (f.boolean("smooth_normals", false)) compute_vertex_normals(object.mesh);
      if (f.has("displacement")) displace_mesh(f.object("displacement"), object.mesh);
      transform_mesh(object.mesh, transform);
      uv_scale = uniform_scale(transform);
      check_extent(f, f.has("transform") ? "transform" : "mesh", object.mesh, Affine{});
    } else {
      read_meso(f.object("meso"), transform, object);
    }
    assign_materials(f, mtl, object);
    if (scene_.materials[object.material].kind == Material::Kind::bi_scale) prepare_bi_scale(f, uv_scale, object);
    f.finish();
    scene_.objects.push_back(std::move(object));
  }

 private:
  void displace_mesh(JsonFields f, TriangleMesh& mesh) {
    const std::string height_path = resolve(f, "height", scene_.base_dir);
    add_input(scene_, f, "height", height_path);
    const double scale = f.number("scale");
    const int subdivisions = f.integer("subdivisions", 4);
    if (subdivisions < 1 || subdivisions > 64) f.fail("subdivisions", "expected an integer in [1, 64]");
    f.finish();
    mesh = displace(mesh, read_image(height_path), scale, subdivisions, scene_.file + ": " + f.path_of("height"));
  }

  void read_meso(JsonFields f, const Affine& transform, SceneObject& object) {
    const std::string tile = resolve(f, "tile", scene_.base_dir);
    add_input(scene_, f, "tile", tile);
    if (lower_extension(tile) == ".vdb") {
      object.mesh = mesh_level_set(tile, f.string("grid", ""));
    } else {
      if (f.has("grid")) f.fail("grid", "only for .vdb tiles");
      object.mesh = load_mesh(tile).mesh;
    }
    object.mesh.triangle_materials.clear();
    const Bounds b = bounds_of(object.mesh);
    double px = b.extent().x, pz = b.extent().z;
    if (f.has("period")) {
      const nlohmann::json& p = f.raw("period");
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() || p[0].get<double>() <= 0 ||
          p[1].get<double>() <= 0)
        f.fail("period", "expected 2 positive numbers (tile period along x and z)");
      px = p[0].get<double>();
      pz = p[1].get<double>();
    }
    if (px <= 0 || pz <= 0) f.fail("tile", "tile has no extent in x or z; give 'period'");
    int nx = 0, nz = 0;
    f.int_pair("repeat", nx, nz);
    if (static_cast<long long>(nx) * nz > 4000000) f.fail("repeat", "at most 4e6 tiles");
    f.finish();
    for (int j = 0; j < nz; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 offset{(i - nx / 2.0) * px - b.lo.x, 0, (j - nz / 2.0) * pz - b.lo.z};
        object.instances.push_back(compose(transform, translation(offset)));
      }
    // The outermost instances bound the patch.
    check_extent(f, "tile", object.mesh, object.instances.front());
    check_extent(f, "tile", object.mesh, object.instances.back());
  }

  // A bi-scale object's uvs are world lengths: they scale with the object, which must
  // therefore scale uniformly; it needs normals for its shell.
  void prepare_bi_scale(JsonFields& f, double uv_scale, SceneObject& object) {
    const std::string key = f.has("mesh") ? "mesh" : "meso";
    if (object.is_instanced()) f.fail("material", "a bi_scale material needs a 'mesh' object with uvs");
    if (!object.triangle_materials.empty()) f.fail("material", "a bi_scale material covers the whole object");
    if (object.mesh.uvs.empty())
      f.fail(key, "the mesh has no uvs, which a bi_scale material needs: parametrise it with brt-compress mesh");
    if (!(uv_scale > 0)) f.fail("transform", "a bi_scale object takes a uniform scale only (uvs are world lengths)");
    for (float& uv : object.mesh.uvs) uv = static_cast<float>(uv * uv_scale);
    if (object.mesh.normals.empty()) compute_vertex_normals(object.mesh);
    // A tile a millionth of the object (a trillion tiles: every pixel an average) or a
    // thousand times it (one texel) is a typo, not a material.
    const double size = length(bounds_of(object.mesh).extent()),
                 tile = scene_.materials[object.material].bi_scale.tile_size;
    if (!(tile >= 1e-6 * size && tile <= 1e3 * size))
      f.fail("material",
             fmt::format("material '{}': tile_size {:g} is {:.3g} times the object's size {:.3g} (its bounding box "
                         "diagonal): expected 1e-6 to 1e3 times it",
                         scene_.materials[object.material].name, tile, tile / size, size));
  }

  // The transform's uniform scale factor, or 0 when it scales unevenly.
  static double uniform_scale(const Affine& a) {
    double lengths[3];
    for (int c = 0; c < 3; ++c)
      lengths[c] = std::sqrt(a.m[0][c] * a.m[0][c] + a.m[1][c] * a.m[1][c] + a.m[2][c] * a.m[2][c]);
    const double s = lengths[0];
    return std::fabs(lengths[1] - s) <= 1e-9 * s && std::fabs(lengths[2] - s) <= 1e-9 * s ? s : 0;
  }

  // Every vertex (through `placement`) finite and within kMaxCoordinate: a scale of 1e300,
  // a huge translation or NaN heights would otherwise make the object vanish silently.
  static void check_extent(const JsonFields& f, const std::string& key, const TriangleMesh& mesh,
                           const Affine& placement) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Vec3 p = placement.point(mesh.position(v));
      if (!within_extent(p))
        f.fail(key, fmt::format("vertex {} lies at ({:g}, {:g}, {:g}) after the transform: expected finite "
                                "coordinates within +-1e15",
                                v, p.x, p.y, p.z));
    }
  }

  void assign_materials(JsonFields& f, const std::vector<MtlMaterial>& mtl, SceneObject& object) {
    if (f.has("material")) {
      const std::string name = f.string("material");
      const auto it = material_index_.find(name);
      if (it == material_index_.end()) f.fail("material", "no material named '" + name + "' in 'materials'");
      object.material = it->second;
    } else if (!mtl.empty() && !object.is_instanced()) {
      std::vector<std::uint32_t> scene_index;
      for (const MtlMaterial& m : mtl) scene_index.push_back(mtl_material(m));
      if (object.mesh.triangle_materials.empty()) {
        object.material = scene_index[0];
      } else {
        for (std::uint32_t t : object.mesh.triangle_materials) object.triangle_materials.push_back(scene_index[t]);
      }
    } else {
      f.fail("material", "missing (required unless an OBJ file brings MTL materials)");
    }
    bool plugin = false;
    for (std::size_t t = 0; t < object.mesh.triangle_count(); ++t)
      plugin = plugin || scene_.materials[object.material_of(t)].kind == Material::Kind::plugin;
    if (object.is_instanced() && (object.emits(scene_.materials) || plugin))
      f.fail("material", "meso objects take surface materials only (no emission, no plugin)");
    if (plugin && object.mesh.normals.empty()) compute_vertex_normals(object.mesh);  // the ABI passes normals
  }

  std::uint32_t mtl_material(const MtlMaterial& m) {
    const std::string name = "mtl:" + m.name;
    if (auto it = material_index_.find(name); it != material_index_.end()) return it->second;
    Material material;
    material.name = name;
    material.bsdf.albedo = {std::min(m.diffuse.r, 1.0), std::min(m.diffuse.g, 1.0), std::min(m.diffuse.b, 1.0)};
    material.emission = m.emission;
    material_index_[name] = static_cast<std::uint32_t>(scene_.materials.size());
    scene_.materials.push_back(material);
    return material_index_[name];
  }

  Scene& scene_;
  std::map<std::string, std::uint32_t> material_index_;
  std::set<std::string> object_names_;
};

}  // namespace

Scene parse_scene(const std::string& json_text, const std::string& file, const std::string& base_dir) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number like 1e999 out of range
    throw Error(file + ": not valid JSON: " + e.what());
  }
  Scene scene;
  scene.file = file;
  scene.base_dir = base_dir;
  JsonFields f(root, file, "");
  scene.inputs.push_back({file, ""});
  scene.camera = read_camera(f.object("camera"));
  if (f.has("environment")) scene.environment = read_environment(f.object("environment"), scene);
  if (f.has("lights")) {
    const nlohmann::json& lights = f.array("lights");
    for (std::size_t i = 0; i < lights.size(); ++i)
      scene.lights.push_back(read_light(JsonFields(lights[i], file, "lights[" + std::to_string(i) + "]")));
  }
  SceneReader reader(scene);
  if (f.has("materials")) reader.read_materials(f);
  const nlohmann::json& objects = f.array("objects");
  for (std::size_t i = 0; i < objects.size(); ++i)
    reader.read_object(JsonFields(objects[i], file, "objects[" + std::to_string(i) + "]"), i);
  if (f.has("brt")) {
    JsonFields brt = f.object("brt");
    // Checked when used (brt mode): a scene renders as ground truth before its transfer exists.
    scene.brt_transfer = resolve_path(brt, "transfer", base_dir);
    scene.brt_lighting = resolve_path(brt, "lighting", base_dir);
    brt.finish();
  }
  if (f.has("integrator")) {
    JsonFields integrator = f.object("integrator");
    scene.integrator.max_depth = integrator.integer("max_depth", scene.integrator.max_depth);
    scene.integrator.rr_depth = integrator.integer("rr_depth", scene.integrator.rr_depth);
    if (scene.integrator.max_depth < 1 || scene.integrator.max_depth > 1024)
      integrator.fail("max_depth", "expected an integer in [1, 1024]");
    if (scene.integrator.rr_depth < 1) integrator.fail("rr_depth", "expected a positive integer");
    integrator.finish();
  }
  f.finish();
  return scene;
}

std::vector<std::string> input_paths(const Scene& scene) {
  std::vector<std::string> out;
  for (const SceneInput& i : scene.inputs) out.push_back(i.path);
  return out;
}

Scene load_scene(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return parse_scene(text.str(), path, base.empty() ? "." : base);
}

}  // namespace brt
