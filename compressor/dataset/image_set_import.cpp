#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

#include "compressor/dataset/importers.h"
#include "core/image/image_io.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

namespace fs = std::filesystem;
using Angles = std::pair<int, int>;  // theta, phi in whole degrees

const std::regex kViewFolder(R"(tv(\d{1,3})[ _]?pv(\d{1,3}))", std::regex::icase);
const std::regex kImage(
    R"(tl(\d{1,3})[ _]?pl(\d{1,3})[ _]?tv(\d{1,3})[ _]?pv(\d{1,3})\.(png|exr|hdr|jpg|jpeg|tif|tiff))",
    std::regex::icase);

Direction to_direction(Angles a) { return direction_from_degrees(a.first, a.second); }

// Angles of a name, checked: theta on the upper hemisphere (0..90 degrees), phi in 0..359.
Angles checked_angles(const std::string& theta, const std::string& phi, const fs::path& where) {
  const Angles a{std::stoi(theta), std::stoi(phi)};
  if (a.first > 90 || a.second >= 360)
    throw Error(fmt::format("{}: theta {} phi {}: expected theta in 0..90 and phi in 0..359 degrees", where.string(),
                            a.first, a.second));
  return a;
}

}  // namespace

MesoDataset import_image_set(const std::string& folder) {
  if (!fs::is_directory(folder)) throw Error(folder + ": not a folder");
  std::map<Angles, std::map<Angles, fs::path>> images;  // view -> light -> file
  std::map<Angles, fs::path> view_folders;
  // Sorted, so that which of two conflicting names is reported first does not depend on the
  // file system's order.
  std::vector<fs::directory_entry> entries(fs::directory_iterator(folder), fs::directory_iterator{});
  std::sort(entries.begin(), entries.end());
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!entry.is_directory() || name == "votf") continue;
    if (!std::regex_match(name, m, kViewFolder))
      throw Error(fmt::format("{}: folder name is not tvTTT_pvPPP (a view)", entry.path().string()));
    const Angles view = checked_angles(m[1], m[2], entry.path());
    const auto [known, fresh] = view_folders.emplace(view, entry.path());
    if (!fresh)
      throw Error(fmt::format("{} and {}: both name view theta {} phi {}", known->second.string(),
                              entry.path().string(), view.first, view.second));
    std::map<Angles, fs::path>& lights = images[view];
    std::vector<fs::directory_entry> files(fs::directory_iterator(entry.path()), fs::directory_iterator{});
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      const std::string fname = file.path().filename().string();
      if (fname.empty() || fname[0] == '.') continue;
      std::smatch f;
      if (!std::regex_match(fname, f, kImage))
        throw Error(fmt::format("{}: file name is not tlTTT_plPPP_tvTTT_pvPPP.(png|exr|...)", file.path().string()));
      if (Angles{std::stoi(f[3]), std::stoi(f[4])} != view)
        throw Error(fmt::format("{}: names view tv{}_pv{} but lies in the folder of view {}", file.path().string(),
                                f[3].str(), f[4].str(), name));
      const Angles light = checked_angles(f[1], f[2], file.path());
      const auto [other, added] = lights.emplace(light, file.path());
      if (!added)
        throw Error(fmt::format("{} and {}: both are the image of light theta {} phi {}", other->second.string(),
                                file.path().string(), light.first, light.second));
    }
    if (lights.empty()) throw Error(entry.path().string() + ": view folder holds no images");
  }
  if (images.empty()) throw Error(folder + ": no view folders (tvTTT_pvPPP) found");
  const std::map<Angles, fs::path>& first = images.begin()->second;
  MesoDataset d;
  for (const auto& [light, path] : first) d.lights.push_back(to_direction(light));
  for (const auto& [view, lights] : images) {
    d.views.push_back(to_direction(view));
    for (const auto& [light, path] : first)
      if (!lights.count(light))
        throw Error(fmt::format("{}: view tv{:03d}_pv{:03d} has no image for light tl{:03d}_pl{:03d} (missing image)",
                                folder, view.first, view.second, light.first, light.second));
    if (lights.size() != first.size())
      throw Error(fmt::format("{}: view tv{:03d}_pv{:03d} has {} lights, the first view {}", folder, view.first,
                              view.second, lights.size(), first.size()));
  }
  Progress progress("reading images", images.size() * first.size());
  for (const auto& [view, lights] : images)
    for (const auto& [light, path] : lights) {
      Image image = read_image(path.string());
      if (d.btf.empty()) {
        d.width = image.width;
        d.height = image.height;
      } else if (image.width != d.width || image.height != d.height) {
        throw Error(fmt::format("{}: image is {}x{}, the others are {}x{} (inconsistent sizes)", path.string(),
                                image.width, image.height, d.width, d.height));
      }
      d.btf.push_back(std::move(image));
      progress.advance();
    }
  progress.finish();
  const fs::path votf = fs::path(folder) / "votf";
  if (fs::is_directory(votf)) {
    for (const auto& [view, lights] : images) {
      const fs::path file = votf / fmt::format("tv{:03d}_pv{:03d}.exr", view.first, view.second);
      const Image sd = read_image(file.string());
      if (sd.width != d.width || sd.height != d.height)
        throw Error(fmt::format("{}: image is {}x{}, the BTF images are {}x{}", file.string(), sd.width, sd.height,
                                d.width, d.height));
      std::vector<float> values(static_cast<std::size_t>(d.width) * d.height);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = sd.rgb[3 * i];
      d.votf.push_back(std::move(values));
    }
  }
  d.units = "source pixel values (8-bit sRGB linearised; float images as stored)";
  d.cosine_included = false;
  d.generation = {{"source", folder}, {"importer", "image set"}};
  return d;
}

}  // namespace brt
