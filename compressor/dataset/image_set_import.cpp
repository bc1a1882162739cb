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

}  // namespace

MesoDataset import_image_set(const std::string& folder) {
  if (!fs::is_directory(folder)) throw Error(folder + ": not a folder");
  std::map<Angles, std::map<Angles, fs::path>> images;  // view -> light -> file
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!entry.is_directory() || name == "votf") continue;
    if (!std::regex_match(name, m, kViewFolder))
      throw Error(fmt::format("{}: folder name is not tvTTT_pvPPP (a view)", entry.path().string()));
    const Angles view{std::stoi(m[1]), std::stoi(m[2])};
    for (const auto& file : fs::directory_iterator(entry.path())) {
      const std::string fname = file.path().filename().string();
      if (fname.empty() || fname[0] == '.') continue;
      std::smatch f;
      if (!std::regex_match(fname, f, kImage))
        throw Error(fmt::format("{}: file name is not tlTTT_plPPP_tvTTT_pvPPP.(png|exr|...)", file.path().string()));
      if (Angles{std::stoi(f[3]), std::stoi(f[4])} != view)
        throw Error(fmt::format("{}: names view tv{}_pv{} but lies in the folder of view {}", file.path().string(),
                                f[3].str(), f[4].str(), name));
      images[view][{std::stoi(f[1]), std::stoi(f[2])}] = file.path();
    }
  }
  if (images.empty()) throw Error(folder + ": no view folders (tvTTT_pvPPP) found");
  const std::map<Angles, fs::path>& first = images.begin()->second;
  if (first.empty()) throw Error(folder + ": the first view folder holds no images");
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
