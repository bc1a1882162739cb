#include "compressor/dataset/dataset.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/image/image_io.h"
#include "core/util/error.h"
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
    out.push_back({{"theta", d.theta_degrees}, {"phi", d.phi_degrees}, {"direction", {d.vector.x, d.vector.y, d.vector.z}}});
  return out;
}

std::vector<Direction> read_directions(const json& j, const std::string& file, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].empty())
    throw Error(fmt::format("{}: {}: expected a non-empty array of directions", file, key));
  std::vector<Direction> out;
  for (std::size_t i = 0; i < j[key].size(); ++i) {
    const json& d = j[key][i];
    if (!d.is_object() || !d.contains("theta") || !d.contains("phi") || !d["theta"].is_number() || !d["phi"].is_number())
      throw Error(fmt::format("{}: {}[{}]: expected {{\"theta\", \"phi\", \"direction\"}}", file, key, i));
    out.push_back(direction_from_degrees(d["theta"], d["phi"]));
    if (d.contains("direction") && d["direction"].is_array() && d["direction"].size() == 3)
      out.back().vector = normalized({d["direction"][0], d["direction"][1], d["direction"][2]});
  }
  return out;
}

Image votf_image(const std::vector<float>& sd, int w, int h) {
  Image image(w, h);
  for (std::size_t i = 0; i < sd.size(); ++i) image.rgb[3 * i] = image.rgb[3 * i + 1] = image.rgb[3 * i + 2] = sd[i];
  return image;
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
        write_image(votf_image(d.votf[v], d.width, d.height), (temporary / "votf" / (angle_name(d.views[v], 'v') + ".exr")).string());
      votf = {{"folder", "votf"}, {"units", "texels"}, {"meaning", "signed distance to the coverage boundary, positive where covered"}};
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
                           {"generation", generation}};
    std::ofstream out((temporary / "manifest.json").string());
    out << manifest.dump(2) << "\n";
    if (!out.flush()) throw Error(dir + ": cannot write manifest.json");
    fs::rename(temporary, dir);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    throw;
  }
}

namespace {

// The manifest's fields (not the images). nlohmann's type errors (a string where a number
// belongs, ...) become messages naming the file.
MesoDataset read_manifest(const json& m, const std::string& file) {
  if (!m.is_object()) throw Error(file + ": expected a JSON object");
  if (m.value("format", "") != "brt-meso-dataset") throw Error(file + ": format: expected \"brt-meso-dataset\"");
  if (m.value("version", 0) != 1) throw Error(file + ": version: expected 1");
  MesoDataset d;
  const json& r = m.contains("resolution") ? m["resolution"] : json();
  if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer() || r[0] < 1 || r[1] < 1)
    throw Error(file + ": resolution: expected [width, height], positive integers");
  d.width = r[0];
  d.height = r[1];
  if (m.contains("tile_size") && m["tile_size"].is_array() && m["tile_size"].size() == 2) {
    d.tile_size[0] = m["tile_size"][0];
    d.tile_size[1] = m["tile_size"][1];
  }
  d.units = m.value("units", "");
  d.cosine_included = m.value("cosine_included", true);
  d.views = read_directions(m, file, "views");
  d.lights = read_directions(m, file, "lights");
  if (m.contains("generation") && m["generation"].is_object())
    for (auto it = m["generation"].begin(); it != m["generation"].end(); ++it)
      d.generation.emplace_back(it.key(), it->is_string() ? it->get<std::string>() : it->dump());
  return d;
}

}  // namespace

MesoDataset read_dataset(const std::string& dir) {
  const std::string file = (fs::path(dir) / "manifest.json").string();
  std::ifstream in(file);
  if (!in) throw Error(file + ": no such file (is " + dir + " a dataset folder?)");
  json m;
  try {
    m = json::parse(in);
  } catch (const json::parse_error& e) {
    throw Error(file + ": not valid JSON: " + e.what());
  }
  MesoDataset d;
  try {
    d = read_manifest(m, file);
  } catch (const json::exception& e) {
    throw Error(file + ": a field has the wrong type: " + e.what());
  }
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
  if (m.contains("votf") && m["votf"].is_object()) {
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
