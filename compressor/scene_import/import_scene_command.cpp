// brt-compress import-scene: a glTF, FBX or COLLADA scene as a brt scene file. Each node's
// meshes become objects (their meshes written as OBJ in world space beside the scene), the
// file's materials Lambert materials of their base colour (or bi-scale materials, by name,
// from --bi-scale), its first camera the scene's camera, its point and directional lights
// the scene's lights.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "compressor/commands.h"
#include "core/geometry/mesh_io.h"
#include "core/geometry/obj_writer.h"
#include "core/geometry/scene_file.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Args {
  std::string input, output, environment;
  std::vector<std::string> bi_scale;  // MATERIAL=ASSET:TILE_SIZE
  std::vector<double> environment_color{1, 1, 1};
  int width = 512, uv_set = 0;
};

struct BiScale {
  std::string asset;
  double tile_size = 0;
};

std::map<std::string, BiScale> parse_bi_scale(const std::vector<std::string>& given) {
  std::map<std::string, BiScale> out;
  for (const std::string& g : given) {
    const std::size_t eq = g.find('='), colon = g.rfind(':');
    double tile = 0;
    std::size_t used = 0;
    try {
      if (colon != std::string::npos && colon > eq) tile = std::stod(g.substr(colon + 1), &used);
    } catch (const std::exception&) {
    }
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos || colon < eq + 2 ||
        used != g.size() - colon - 1 || !(tile > 0) || !std::isfinite(tile))
      throw Error(fmt::format("--bi-scale {}: expected MATERIAL=ASSET.brt:TILE_SIZE (a tile size > 0)", g));
    const std::string asset = g.substr(eq + 1, colon - eq - 1);
    check_input_file(asset);
    out[g.substr(0, eq)] = {asset, tile};
  }
  return out;
}

// A file name of an object's name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string file_name_of(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return out.empty() || out[0] == '.' ? "_" + out : out;
}

json rgb(Rgb c) { return {c.r, c.g, c.b}; }
json vec(Vec3 v) { return {v.x, v.y, v.z}; }
double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// The camera, or one that frames the objects from +z when the file has none.
json camera_of(const SceneFile& file, int width) {
  Bounds b;
  for (const SceneFileObject& o : file.objects) {
    const Bounds ob = bounds_of(o.mesh);
    b.lo = {std::min(b.lo.x, ob.lo.x), std::min(b.lo.y, ob.lo.y), std::min(b.lo.z, ob.lo.z)};
    b.hi = {std::max(b.hi.x, ob.hi.x), std::max(b.hi.y, ob.hi.y), std::max(b.hi.z, ob.hi.z)};
  }
  const Vec3 centre = 0.5 * (b.lo + b.hi);
  const double radius = std::max(1e-6, 0.5 * length(b.extent()));
  if (!file.camera) {
    fmt::print("no camera in the file: one looking at the objects' centre from +z\n");
    return {{"eye", vec(centre + Vec3{0, 0.5 * radius, 3 * radius})},
            {"look_at", vec(centre)},
            {"fov", 40},
            {"resolution", {width, width}}};
  }
  const SceneFileCamera& c = *file.camera;
  // look_at on the view ray, nearest the objects' centre (the viewer orbits about it).
  const double along = std::max(dot(centre - c.eye, c.direction), 1e-3 * radius);
  const int height = std::max(1, int(std::lround(width / (c.aspect > 0 ? c.aspect : 1.0))));
  return {{"eye", vec(c.eye)},
          {"look_at", vec(c.eye + along * c.direction)},
          {"up", vec(c.up)},
          {"fov", c.vertical_fov},
          {"resolution", {width, height}}};
}

void import_scene(const Args& a) {
  check_output_extension(a.output, ".json", "--output");
  const std::map<std::string, BiScale> bi_scale = parse_bi_scale(a.bi_scale);
  const SceneFile file = read_scene_file(a.input, a.uv_set);
  const fs::path scene_dir = fs::absolute(a.output).parent_path();
  const fs::path mesh_dir = scene_dir / (fs::path(a.output).stem().string() + "_meshes");
  // The materials: bi-scale where named, else Lambert of the base colour.
  json materials = json::object();
  for (const auto& [name, b] : bi_scale)
    if (std::none_of(file.materials.begin(), file.materials.end(),
                     [&](const MtlMaterial& m) { return m.name == name; })) {
      std::string names;
      for (const MtlMaterial& m : file.materials) names += (names.empty() ? "'" : ", '") + m.name + "'";
      throw Error(
          fmt::format("--bi-scale {}: {} has no material of that name (its objects use {})", name, a.input, names));
    }
  for (const MtlMaterial& m : file.materials) {
    const auto b = bi_scale.find(m.name);
    if (b != bi_scale.end()) {
      materials[m.name] = {{"type", "bi_scale"},
                           {"asset", fs::relative(fs::absolute(b->second.asset), scene_dir).string()},
                           {"tile_size", b->second.tile_size}};
    } else {
      json lambert = {{"type", "lambert"},
                      {"albedo", {clamp01(m.diffuse.r), clamp01(m.diffuse.g), clamp01(m.diffuse.b)}}};
      if (m.emission.r > 0 || m.emission.g > 0 || m.emission.b > 0) lambert["emission"] = rgb(m.emission);
      materials[m.name] = lambert;
    }
  }
  // The objects and their meshes' files.
  std::vector<std::string> inputs = {a.input}, outputs = {a.output};
  if (fs::path(a.input).extension() == ".gltf")
    for (const std::string& buffer : gltf_buffer_files(a.input)) inputs.push_back(buffer);
  for (const SceneFileObject& o : file.objects)
    outputs.push_back((mesh_dir / (file_name_of(o.name) + ".obj")).string());
  // Everything checked before the first file is written.
  for (const SceneFileObject& o : file.objects)
    if (bi_scale.count(file.materials[o.material].name) && o.mesh.uvs.empty())
      throw Error(fmt::format("{}: node '{}' has material '{}', bi-scale by --bi-scale, but no uvs (uv set {})",
                              a.input, o.name, file.materials[o.material].name, a.uv_set));
  if (!a.environment.empty()) check_input_file(a.environment);
  const bool made_folder = fs::create_directories(mesh_dir);
  try {
    check_output_paths(inputs, outputs);
  } catch (const Error&) {
    if (made_folder) fs::remove(mesh_dir);  // (empty: nothing was written into it)
    throw;
  }
  json objects = json::array();
  for (std::size_t i = 0; i < file.objects.size(); ++i) {
    const SceneFileObject& o = file.objects[i];
    const std::string& material = file.materials[o.material].name;
    write_obj(o.mesh, outputs[i + 1], {"from " + a.input + ", node '" + o.name + "', in world space"});
    objects.push_back(
        {{"name", o.name}, {"mesh", fs::relative(outputs[i + 1], scene_dir).string()}, {"material", material}});
  }
  json lights = json::array();
  for (const SceneFileLight& l : file.lights)
    lights.push_back(l.directional
                         ? json{{"type", "directional"}, {"direction", vec(l.vector)}, {"irradiance", rgb(l.colour)}}
                         : json{{"type", "point"}, {"position", vec(l.vector)}, {"intensity", rgb(l.colour)}});
  json environment = {{"color", a.environment_color}};
  if (!a.environment.empty()) {
    environment = {{"map", fs::relative(fs::absolute(a.environment), scene_dir).string()}};
  }
  const json scene = {{"camera", camera_of(file, a.width)},
                      {"environment", environment},
                      {"lights", lights},
                      {"materials", materials},
                      {"objects", objects}};
  const std::string text = scene.dump(2) + "\n";
  write_file_atomically(a.output, std::vector<std::uint8_t>(text.begin(), text.end()));
  fmt::print("imported {}: {} objects, {} materials ({} bi-scale), {}, {} lights{}; wrote {} and {} meshes in {}\n",
             a.input, file.objects.size(), file.materials.size(), bi_scale.size(),
             file.camera ? "its camera" : "a camera made to frame it", file.lights.size(),
             file.lights_left_out ? fmt::format(" ({} spot or area lights left out)", file.lights_left_out) : "",
             a.output, file.objects.size(), mesh_dir.string());
}

}  // namespace

Command add_import_scene_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "import-scene", "a glTF 2.0, FBX or COLLADA scene as a brt scene file (objects, materials, camera, lights)");
  auto a = std::make_shared<Args>();
  app->add_option("IN", a->input, "the scene: .gltf/.glb, .fbx or .dae")->required();
  app->add_option("-o,--output", a->output,
                  "scene file to write (OUT.json); each object's mesh goes to OUT_meshes/NAME.obj beside it")
      ->required();
  app->add_option("--bi-scale", a->bi_scale,
                  "MATERIAL=ASSET.brt:TILE_SIZE: the file's material of that name becomes a bi_scale material of the "
                  "asset (brt-compress material) with tiles TILE_SIZE uv units wide; repeatable");
  app->add_option("--environment", a->environment, "lat-long map lighting the scene (default: --environment-color)");
  app->add_option("--environment-color", a->environment_color, "constant environment radiance R G B")
      ->expected(3)
      ->capture_default_str();
  app->add_option("--width", a->width, "image width; the height follows the camera's aspect")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  app->add_option("--uv-set", a->uv_set, "which of the file's uv sets the meshes keep")
      ->check(CLI::Range(0, 7))
      ->capture_default_str();
  return {app, [a] { import_scene(*a); }};
}

}  // namespace brt
