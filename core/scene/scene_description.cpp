// Scene file -> SceneDescription. Every key is read through JsonFields, so unknown keys,
// wrong types and missing files are errors naming the file and key path.
#include "core/scene/scene_description.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/geometry/mesh_io.h"
#include "core/json/json_fields.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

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

class Describer {
 public:
  explicit Describer(SceneDescription& d) : d_(d) {}

  // Records the file at `key` of `f` as an input of the scene.
  void add_input(const JsonFields& f, const std::string& key, const std::string& path, const std::string& what = "") {
    d_.inputs.push_back({path, f.path_of(key) + what});
  }

  void read_environment(JsonFields f) {
    if (f.has("map") == f.has("color")) f.fail("map", "give exactly one of 'map' (lat-long image) and 'color'");
    if (f.has("map")) {
      d_.environment_map = resolve(f, "map", d_.base_dir);
      add_input(f, "map", d_.environment_map);
      d_.environment.map_path = d_.environment_map;
    } else {
      d_.environment.color = f.rgb("color", {});
    }
    d_.environment.rotation_degrees = f.number("rotation", 0);
    d_.environment.scale = f.number("scale", 1);
    if (d_.environment.scale < 0) f.fail("scale", "expected a non-negative number");
    f.finish();
  }

  void read_materials(JsonFields& f) {
    const nlohmann::json& all = f.raw("materials");
    if (!all.is_object()) f.fail("materials", "expected an object of named materials");
    JsonFields materials(all, d_.file, "materials");
    for (auto it = all.begin(); it != all.end(); ++it) {
      material_names_.insert(it.key());
      d_.materials.push_back(read_material(materials.object(it.key()), it.key()));
    }
  }

  void read_object(JsonFields f, std::size_t index) {
    ObjectDescription o;
    o.key = "objects[" + std::to_string(index) + "]";
    o.name = f.string("name", o.key);
    // Transfers and plugins find an object's data by its name.
    if (!object_names_.insert(o.name).second)
      f.fail("name", "another object is named '" + o.name + "' already: object names must be unique");
    o.has_transform = f.has("transform");
    if (o.has_transform) o.transform = read_transform(f.object("transform"));
    if (f.has("mesh") == f.has("meso")) f.fail("mesh", "give exactly one of 'mesh' and 'meso'");
    if (f.has("mesh")) {
      o.mesh = resolve(f, "mesh", d_.base_dir);
      add_input(f, "mesh", o.mesh);
      for (const std::string& mtl : obj_material_libraries(o.mesh))
        if (fs::is_regular_file(mtl)) add_input(f, "mesh", mtl, ": MTL");
      if (fs::path(o.mesh).extension() == ".gltf")
        for (const std::string& buffer : gltf_buffer_files(o.mesh)) add_input(f, "mesh", buffer, ": glTF buffer");
      o.uv_set = f.integer("uv_set", 0);
      if (o.uv_set < 0 || o.uv_set > 7) f.fail("uv_set", "expected a uv set index in [0, 7]");
      o.smooth_normals = f.boolean("smooth_normals", false);
      if (f.has("displacement")) o.displacement = read_displacement(f.object("displacement"));
    } else {
      o.meso = read_meso(f.object("meso"));
    }
    if (f.has("regions")) {
      read_regions(f, o);
    } else if (f.has("material")) {
      o.material = f.string("material");
      if (!material_names_.count(o.material))
        f.fail("material", "no material named '" + o.material + "' in 'materials'");
    } else if (o.meso) {
      f.fail("material", "missing (a meso object names its material)");
    }
    f.finish();
    d_.objects.push_back(std::move(o));
  }

  void read_regions(JsonFields& f, ObjectDescription& o) {
    if (o.meso) f.fail("regions", "a meso object has one material: give 'material'");
    if (f.has("material")) f.fail("regions", "give 'material' or 'regions', not both");
    const nlohmann::json& regions = f.raw("regions");
    if (!regions.is_object() || regions.empty())
      f.fail("regions", "expected an object giving each of the mesh's MTL material names a material");
    for (auto it = regions.begin(); it != regions.end(); ++it) {
      if (!it->is_string() || !material_names_.count(it->get<std::string>()))
        f.fail("regions." + it.key(), "expected the name of a material in 'materials'");
      o.regions.emplace_back(it.key(), it->get<std::string>());
    }
  }

  void read_brt(JsonFields brt) {
    // Checked when used (brt mode): a scene renders as ground truth before its transfer exists.
    d_.brt_transfer = resolve_path(brt, "transfer", d_.base_dir);
    d_.brt_lighting = resolve_path(brt, "lighting", d_.base_dir);
    brt.finish();
  }

 private:
  // The files a plugin's parameters name: every string value that is an existing file,
  // relative to the scene's folder (the host cannot know which keys a plugin reads as paths).
  void add_plugin_inputs(const JsonFields& f, const nlohmann::json& parameters) {
    for (auto it = parameters.begin(); it != parameters.end(); ++it) {
      if (!it->is_string()) continue;
      const fs::path p(it->get<std::string>());
      const fs::path full = p.is_absolute() ? p : fs::path(d_.base_dir) / p;
      std::error_code ec;
      if (!p.empty() && fs::is_regular_file(full, ec)) add_input(f, "parameters", full.string(), "." + it.key());
    }
  }

  // What a bi-scale material's asset records of its tile's geometry: the ground truth reads it.
  void add_tile_source_input(const JsonFields& f, const std::string& asset, const TileSource& tile) {
    if (tile.path.empty() || (tile.kind != TileSource::Kind::level_set && tile.kind != TileSource::Kind::height_field))
      return;
    const fs::path p(tile.path);
    add_input(f, "asset", (p.is_absolute() ? p : fs::path(asset).parent_path() / p).string(), ": tile source");
  }

  Material read_material(JsonFields f, const std::string& name) {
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
        add_plugin_inputs(f, p);
      } else {
        m.parameters_json = "{}";
      }
    } else if (type == "bi_scale") {
      m.kind = Material::Kind::bi_scale;
      m.bi_scale.asset = resolve(f, "asset", d_.base_dir);
      add_input(f, "asset", m.bi_scale.asset);
      m.bi_scale.tile_size = f.number("tile_size");
      if (!(m.bi_scale.tile_size > 0)) f.fail("tile_size", "expected a positive world length (one tile)");
      try {
        m.bi_scale.material = std::make_shared<const MaterialAsset>(read_material_asset(m.bi_scale.asset));
      } catch (const Error& e) {
        f.fail("asset", e.what());
      }
      add_tile_source_input(f, m.bi_scale.asset, m.bi_scale.material->tile);
    } else {
      f.fail("type",
             "expected 'lambert', 'conductor', 'coated', 'emitter', 'plugin' or 'bi_scale', got '" + type + "'");
    }
    if (m.kind == Material::Kind::surface) m.emission = f.rgb("emission", {});
    f.finish();
    return m;
  }

  ObjectDescription::Displacement read_displacement(JsonFields f) {
    ObjectDescription::Displacement d;
    d.height = resolve(f, "height", d_.base_dir);
    add_input(f, "height", d.height);
    d.scale = f.number("scale");
    d.subdivisions = f.integer("subdivisions", 4);
    if (d.subdivisions < 1 || d.subdivisions > 64) f.fail("subdivisions", "expected an integer in [1, 64]");
    f.finish();
    return d;
  }

  ObjectDescription::Meso read_meso(JsonFields f) {
    ObjectDescription::Meso m;
    m.tile = resolve(f, "tile", d_.base_dir);
    add_input(f, "tile", m.tile);
    std::string ext = fs::path(m.tile).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".vdb")
      m.grid = f.string("grid", "");
    else if (f.has("grid"))
      f.fail("grid", "only for .vdb tiles");
    if (f.has("period")) {
      const nlohmann::json& p = f.raw("period");
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() || p[0].get<double>() <= 0 ||
          p[1].get<double>() <= 0)
        f.fail("period", "expected 2 positive numbers (tile period along x and z)");
      m.period = std::pair{p[0].get<double>(), p[1].get<double>()};
    }
    f.int_pair("repeat", m.nx, m.nz);
    if (static_cast<long long>(m.nx) * m.nz > 4000000) f.fail("repeat", "at most 4e6 tiles");
    f.finish();
    return m;
  }

  SceneDescription& d_;
  std::set<std::string> material_names_, object_names_;
};

}  // namespace

SceneDescription describe_scene_text(const std::string& json_text, const std::string& file,
                                     const std::string& base_dir) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number like 1e999 out of range
    throw Error(file + ": not valid JSON: " + e.what());
  }
  SceneDescription d;
  d.file = file;
  d.base_dir = base_dir;
  d.inputs.push_back({file, ""});
  Describer describer(d);
  JsonFields f(root, file, "");
  d.camera = read_camera(f.object("camera"));
  if (f.has("environment")) describer.read_environment(f.object("environment"));
  if (f.has("lights")) {
    const nlohmann::json& lights = f.array("lights");
    for (std::size_t i = 0; i < lights.size(); ++i)
      d.lights.push_back(read_light(JsonFields(lights[i], file, "lights[" + std::to_string(i) + "]")));
  }
  if (f.has("materials")) describer.read_materials(f);
  const nlohmann::json& objects = f.array("objects");
  for (std::size_t i = 0; i < objects.size(); ++i)
    describer.read_object(JsonFields(objects[i], file, "objects[" + std::to_string(i) + "]"), i);
  if (f.has("brt")) describer.read_brt(f.object("brt"));
  if (f.has("integrator")) {
    JsonFields integrator = f.object("integrator");
    d.integrator.max_depth = integrator.integer("max_depth", d.integrator.max_depth);
    d.integrator.rr_depth = integrator.integer("rr_depth", d.integrator.rr_depth);
    if (d.integrator.max_depth < 1 || d.integrator.max_depth > 1024)
      integrator.fail("max_depth", "expected an integer in [1, 1024]");
    if (d.integrator.rr_depth < 1) integrator.fail("rr_depth", "expected a positive integer");
    integrator.finish();
  }
  f.finish();
  return d;
}

SceneDescription describe_scene(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  return describe_scene_text(text.str(), path, base.empty() ? "." : base);
}

std::vector<std::string> input_paths(const std::vector<SceneInput>& inputs) {
  std::vector<std::string> out;
  for (const SceneInput& i : inputs) out.push_back(i.path);
  return out;
}

}  // namespace brt
