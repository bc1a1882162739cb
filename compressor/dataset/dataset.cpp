#include "compressor/dataset/dataset.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/image/image_io.h"
#include "core/json/json_fields.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/interrupt.h"
#include "core/util/progress.h"

namespace brt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string image_name(const Direction& light, const Direction& view) {
  return angle_name(view, 'v') + "/" + angle_name(light, 'l') + "_" + angle_name(view, 'v') + ".exr";
}

json directions_json(const std::vector<Direction>& ds) {
  json out = json::array();
  for (const Direction& d : ds)
    out.push_back(
        {{"theta", d.theta_degrees}, {"phi", d.phi_degrees}, {"direction", {d.vector.x, d.vector.y, d.vector.z}}});
  return out;
}

std::vector<Direction> read_directions(JsonFields& manifest, const char* key) {
  const json& list = manifest.array(key);
  if (list.empty()) manifest.fail(key, "expected a non-empty array of directions");
  std::vector<Direction> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonFields d = manifest.element(key, i);
    out.push_back(direction_from_degrees(d.number("theta"), d.number("phi")));
    // The exact unit vector (the angles are rounded for names); absent: from the angles.
    if (d.has("direction")) {
      const Vec3 v = d.vec3("direction");
      if (!(length(v) > 0)) d.fail("direction", "expected a non-zero vector");
      out.back().vector = normalized(v);
    }
    d.finish();
  }
  return out;
}

Image votf_image(const std::vector<float>& sd, int w, int h) {
  Image image(w, h);
  for (std::size_t i = 0; i < sd.size(); ++i) image.rgb[3 * i] = image.rgb[3 * i + 1] = image.rgb[3 * i + 2] = sd[i];
  return image;
}

json tile_json(const TileSource& t) {
  json out = {{"kind", kind_name(t.kind)}};
  if (t.kind == TileSource::Kind::measured) return out;
  if (t.kind == TileSource::Kind::procedural) {
    out["name"] = t.name;
    out["parameters"] = t.parameters;
    out["voxel"] = t.voxel;
  } else {
    out["path"] = t.path;
    if (t.kind == TileSource::Kind::level_set) out["grid"] = t.grid;
    if (t.kind == TileSource::Kind::height_field) out["height_scale"] = t.height_scale;
  }
  const Reflectance& r = t.reflectance;
  out["reflectance"] = {{"albedo", r.albedo},
                        {"tint", {r.tint.r, r.tint.g, r.tint.b}},
                        {"specular", r.specular},
                        {"roughness", r.roughness}};
  out["shell"] = {t.shell_bottom, t.shell_top};
  out["mesh_crc32"] = fmt::format("{:08x}", t.mesh_crc);
  return out;
}

TileSource read_tile(JsonFields f) {
  TileSource t;
  const std::string kind = f.string("kind");
  if (kind == "measured") {
    f.finish();
    return t;
  }
  if (kind == "procedural") {
    t.kind = TileSource::Kind::procedural;
    t.name = f.string("name");
    const json& p = f.raw("parameters");
    if (!p.is_object()) f.fail("parameters", "expected an object of numbers");
    JsonFields params(p, f.file(), f.path_of("parameters"));
    for (auto it = p.begin(); it != p.end(); ++it) t.parameters[it.key()] = params.number(it.key());
    t.voxel = f.number("voxel");
  } else if (kind == "level_set" || kind == "height_field") {
    t.kind = kind == "level_set" ? TileSource::Kind::level_set : TileSource::Kind::height_field;
    t.path = f.string("path");
    if (t.kind == TileSource::Kind::level_set) t.grid = f.string("grid", "");
    if (t.kind == TileSource::Kind::height_field) t.height_scale = f.number("height_scale");
  } else {
    f.fail("kind", "expected measured, procedural, level_set or height_field, got '" + kind + "'");
  }
  JsonFields r = f.object("reflectance");
  t.reflectance.albedo = r.number("albedo");
  t.reflectance.tint = r.rgb("tint", {1, 1, 1});
  t.reflectance.specular = r.number("specular");
  t.reflectance.roughness = r.number("roughness");
  r.finish();
  f.number_pair("shell", t.shell_bottom, t.shell_top);
  const std::string crc = f.string("mesh_crc32");
  char* end = nullptr;
  t.mesh_crc = static_cast<std::uint32_t>(std::strtoul(crc.c_str(), &end, 16));
  if (crc.empty() || *end != '\0') f.fail("mesh_crc32", "expected 8 hexadecimal digits");
  f.finish();
  return t;
}

}  // namespace

void check_dataset_destination(const std::string& dir) {
  if (fs::exists(dir)) throw Error(dir + ": already exists (datasets are never overwritten; remove it first)");
  const fs::path parent = fs::absolute(dir).parent_path();
  if (!fs::is_directory(parent)) throw Error(dir + ": folder " + parent.string() + " does not exist");
  if (access(parent.c_str(), W_OK) != 0) throw Error(dir + ": folder " + parent.string() + " is not writable");
}

// Two directions whose names round to the same whole degrees would overwrite each other.
void check_unique_names(const std::vector<Direction>& ds, char kind) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const std::string name = angle_name(ds[i], kind);
    if (!seen.emplace(name, i).second)
      throw Error(fmt::format("{} directions {} and {} both round to {} in whole degrees; use a coarser direction set",
                              kind == 'v' ? "view" : "light", seen[name], i, name));
  }
}

void write_dataset(const MesoDataset& d, const std::string& dir) {
  check_dataset_destination(dir);
  check_unique_names(d.views, 'v');
  check_unique_names(d.lights, 'l');
  const fs::path temporary = fs::path(dir).string() + fmt::format(".partial-{}", getpid());
  const int interrupt_slot = register_temporary(temporary.string(), true);
  fs::remove_all(temporary);
  try {
    for (const Direction& v : d.views) fs::create_directories(temporary / angle_name(v, 'v'));
    Progress progress("writing images", d.btf.size());
    for (std::size_t v = 0; v < d.views.size(); ++v)
      for (std::size_t l = 0; l < d.lights.size(); ++l) {
        write_image(d.image(v, l), (temporary / image_name(d.lights[l], d.views[v])).string());
        progress.advance();
      }
    progress.finish();
    json votf = nullptr;
    if (!d.votf.empty()) {
      fs::create_directories(temporary / "votf");
      for (std::size_t v = 0; v < d.views.size(); ++v)
        write_image(votf_image(d.votf[v], d.width, d.height),
                    (temporary / "votf" / (angle_name(d.views[v], 'v') + ".exr")).string());
      votf = {{"folder", "votf"},
              {"units", "texels"},
              {"meaning", "signed distance to the coverage boundary, positive where covered"}};
    }
    json generation = json::object();
    for (const auto& [k, v] : d.generation) generation[k] = v;
    const json manifest = {{"format", "brt-meso-dataset"},
                           {"version", 1},
                           {"resolution", {d.width, d.height}},
                           {"tile_size", {d.tile_size[0], d.tile_size[1]}},
                           {"frame", "+Y is the surface normal; theta from +Y, phi from +X towards +Z, degrees"},
                           {"units", d.units},
                           {"cosine_included", d.cosine_included},
                           {"views", directions_json(d.views)},
                           {"lights", directions_json(d.lights)},
                           {"votf", votf},
                           {"generation", generation},
                           {"tile", tile_json(d.tile)}};
    std::ofstream out((temporary / "manifest.json").string());
    out << manifest.dump(2) << "\n";
    if (!out.flush()) throw Error(dir + ": cannot write manifest.json");
    const DeferInterrupts deferred;  // renamed and unregistered as one step
    fs::rename(temporary, dir);
    unregister_temporary(interrupt_slot);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    unregister_temporary(interrupt_slot);
    throw;
  }
}

namespace {

// The manifest's fields (not the images), strictly: every key known, every value checked.
MesoDataset read_manifest(const json& m, const std::string& file, bool& has_votf) {
  JsonFields f(m, file, "");
  if (f.string("format") != "brt-meso-dataset") f.fail("format", "expected \"brt-meso-dataset\"");
  if (f.integer("version") != 1) f.fail("version", "expected 1");
  MesoDataset d;
  f.int_pair("resolution", d.width, d.height);
  if (f.has("tile_size")) {
    f.number_pair("tile_size", d.tile_size[0], d.tile_size[1]);
    if (!(d.tile_size[0] > 0 && d.tile_size[1] > 0)) f.fail("tile_size", "expected 2 positive numbers");
  }
  f.string("frame", "");  // a description for readers of the file
  d.units = f.string("units", "");
  d.cosine_included = f.boolean("cosine_included", true);
  d.views = read_directions(f, "views");
  d.lights = read_directions(f, "lights");
  has_votf = f.has("votf") && !f.raw("votf").is_null();
  if (has_votf) {
    JsonFields votf = f.object("votf");
    if (votf.string("folder") != "votf") votf.fail("folder", "expected \"votf\"");
    votf.string("units", "");
    votf.string("meaning", "");
    votf.finish();
  }
  if (f.has("tile")) d.tile = read_tile(f.object("tile"));
  if (f.has("generation")) {
    const json& raw = f.raw("generation");  // free-form: how the dataset was made
    if (!raw.is_object()) f.fail("generation", "expected an object");
    for (auto it = raw.begin(); it != raw.end(); ++it)
      d.generation.emplace_back(it.key(), it->is_string() ? it->get<std::string>() : it->dump());
  }
  f.finish();
  return d;
}

}  // namespace

MesoDataset read_dataset(const std::string& dir) {
  const std::string file = (fs::path(dir) / "manifest.json").string();
  if (!fs::exists(file)) throw Error(file + ": no such file (is " + dir + " a dataset folder?)");
  check_input_file(file);
  std::ifstream in(file);
  if (!in) throw Error(file + ": no such file (is " + dir + " a dataset folder?)");
  json m;
  try {
    m = json::parse(in);
  } catch (const json::exception& e) {  // syntax, or a number like 1e999 out of range
    throw Error(file + ": not valid JSON: " + e.what());
  }
  bool has_votf = false;
  MesoDataset d = read_manifest(m, file, has_votf);
  Progress progress("reading images", d.views.size() * d.lights.size());
  for (const Direction& v : d.views)
    for (const Direction& l : d.lights) {
      const std::string path = (fs::path(dir) / image_name(l, v)).string();
      d.btf.push_back(read_image(path));
      if (d.btf.back().width != d.width || d.btf.back().height != d.height)
        throw Error(fmt::format("{}: image is {}x{}, the manifest says {}x{}", path, d.btf.back().width,
                                d.btf.back().height, d.width, d.height));
      progress.advance();
    }
  progress.finish();
  if (has_votf) {
    for (const Direction& v : d.views) {
      const std::string path = (fs::path(dir) / "votf" / (angle_name(v, 'v') + ".exr")).string();
      const Image sd = read_image(path);
      if (sd.width != d.width || sd.height != d.height)
        throw Error(fmt::format("{}: image is {}x{}, expected {}x{}", path, sd.width, sd.height, d.width, d.height));
      std::vector<float> values(static_cast<std::size_t>(d.width) * d.height);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = sd.rgb[3 * i];
      d.votf.push_back(std::move(values));
    }
  }
  return d;
}

Tensor btf_tensor(const MesoDataset& d) {
  const std::size_t L = d.lights.size(), V = d.views.size(), W = d.width, H = d.height;
  Tensor t({L, V, W, H, 3});
  for (std::size_t v = 0; v < V; ++v)
    for (std::size_t l = 0; l < L; ++l) {
      const Image& image = d.image(v, l);
      for (std::size_t y = 0; y < H; ++y)
        for (std::size_t x = 0; x < W; ++x)
          for (std::size_t c = 0; c < 3; ++c)
            t[(((l * V + v) * W + x) * H + y) * 3 + c] = image.rgb[(y * W + x) * 3 + c];
    }
  return t;
}

Tensor votf_tensor(const MesoDataset& d) {
  const std::size_t V = d.views.size(), W = d.width, H = d.height;
  Tensor t({V, W, H});
  for (std::size_t v = 0; v < V; ++v)
    for (std::size_t y = 0; y < H; ++y)
      for (std::size_t x = 0; x < W; ++x) t[(v * W + x) * H + y] = d.votf[v][y * W + x];
  return t;
}

}  // namespace brt
