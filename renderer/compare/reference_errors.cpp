#include "renderer/compare/reference_errors.h"

#include <fmt/format.h>

#include <cmath>

#include "core/image/image_io.h"
#include "core/image/metrics.h"
#include "core/util/error.h"

namespace brt {
namespace {

nlohmann::json finite_or_string(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(std::isnan(x) ? "nan" : "inf");
}

nlohmann::json noise_free_json(const NoiseFreeError& e) {
  return {{"relative", finite_or_string(e.relative)},
          {"squared", finite_or_string(e.squared)},
          {"reference_noise", finite_or_string(e.reference_noise)}};
}

// The mean luminance of `image` over `mask` divided by the reference's.
double mean_ratio(const Image& image, const Image& reference, const std::vector<bool>& mask) {
  double a = 0, g = 0;
  for (std::size_t p = 0; p < mask.size(); ++p)
    if (mask[p]) {
      const int x = int(p % image.width), y = int(p / image.width);
      a += luminance(image.at(x, y));
      g += luminance(reference.at(x, y));
    }
  return g > 0 ? a / g : std::nan("");
}

// Relative L2 error over a mask, against the first reference.
double masked_relative(const Image& image, const Image& reference, const std::vector<bool>& mask) {
  double d2 = 0, r2 = 0;
  for (std::size_t p = 0; p < mask.size(); ++p)
    if (mask[p])
      for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
        const double d = double(image.rgb[c]) - reference.rgb[c];
        d2 += d * d;
        r2 += double(reference.rgb[c]) * reference.rgb[c];
      }
  return r2 > 0 ? std::sqrt(d2 / r2) : std::nan("");
}

// The object names of a reference brt-render wrote, or none.
std::vector<std::string> object_names(const std::string& path) {
  const std::string text = read_attribute(path, kObjectsAttribute);
  if (text.empty()) return {};
  const nlohmann::json names = nlohmann::json::parse(text, nullptr, false);
  if (!names.is_array()) throw Error(path + ": attribute " + kObjectsAttribute + " is not a JSON array of names");
  std::vector<std::string> out;
  for (const nlohmann::json& n : names) {
    if (!n.is_string()) throw Error(path + ": attribute " + kObjectsAttribute + " is not a JSON array of names");
    out.push_back(n.get<std::string>());
  }
  return out;
}

// sqrt(sum (a - b)^2 / sum R1 R2) over a mask (every pixel when null), and the same over the
// references' noise when there are two.
nlohmann::json distance_json(const Image& a, const Image& b, const ReferenceImages& references,
                             const std::vector<bool>* mask) {
  const Image& g1 = references.images.front();
  const Image& g2 = references.images.size() == 2 ? references.images[1] : g1;
  double d2 = 0, norm = 0;
  for (std::size_t p = 0; p < a.rgb.size() / 3; ++p)
    if (!mask || (*mask)[p])
      for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
        const double d = double(a.rgb[c]) - b.rgb[c];
        d2 += d * d;
        norm += double(g1.rgb[c]) * g2.rgb[c];
      }
  const double relative = norm > 0 ? std::sqrt(d2 / norm) : std::nan("");
  nlohmann::json out = {{"relative", finite_or_string(relative)}};
  if (references.images.size() == 2) {
    const double noise = noise_free_error(a, g1, g2, mask).reference_noise;
    out["in_reference_noise"] = finite_or_string(noise > 0 ? relative / noise : std::nan(""));
  }
  return out;
}

}  // namespace

std::vector<ImageRegion> reference_regions(const ReferenceImages& references) {
  if (references.paths.empty()) return {};
  const std::vector<float> ids = read_channel(references.paths.front(), kObjectIdChannel);
  const std::vector<std::string> names = object_names(references.paths.front());
  if (ids.empty() || names.empty()) return {};
  const Image& first = references.images.front();
  return image_regions(ids, first.width, first.height, names, first);
}

ReferenceImages read_references(const std::vector<std::string>& paths, int width, int height) {
  if (paths.size() > 2)
    throw Error(
        fmt::format("--reference given {} times: expected one ground truth, or two at different seeds", paths.size()));
  ReferenceImages out{paths, {}};
  for (const std::string& path : paths) {
    out.images.push_back(read_image(path));
    const Image& r = out.images.back();
    if (r.width != width || r.height != height)
      throw Error(
          fmt::format("{}: reference is {}x{}, the scene renders {}x{}", path, r.width, r.height, width, height));
  }
  return out;
}

nlohmann::json reference_errors(const Image& render, const ReferenceImages& references,
                                const std::vector<ImageRegion>& found) {
  const Image& g1 = references.images.front();
  const ImageError e = compare_images(render, g1);
  nlohmann::json out = {{"rmse", e.rmse}, {"psnr", finite_or_string(e.psnr)}, {"relative", e.relative}};
  const bool two = references.images.size() == 2;
  if (two) out["noise_free"] = noise_free_json(noise_free_error(render, g1, references.images[1]));
  if (found.empty()) return out;
  nlohmann::json regions = nlohmann::json::object();
  for (const ImageRegion& r : found) {
    nlohmann::json entry = {{"pixels", r.pixels},
                            {"relative", finite_or_string(masked_relative(render, g1, r.mask))},
                            {"mean_ratio", finite_or_string(mean_ratio(render, g1, r.mask))}};
    if (two) entry["noise_free"] = noise_free_json(noise_free_error(render, g1, references.images[1], &r.mask));
    regions[r.name] = entry;
  }
  out["regions"] = regions;
  return out;
}

Image read_versus(const std::string& path, int width, int height) {
  Image other = read_image(path);
  if (other.width != width || other.height != height)
    throw Error(
        fmt::format("{}: --versus image is {}x{}, the scene renders {}x{}", path, other.width, other.height, width, height));
  return other;
}

nlohmann::json versus_render(const Image& render, const std::string& other_path, const Image& other,
                             const ReferenceImages& references, const std::vector<ImageRegion>& found) {
  nlohmann::json out = distance_json(render, other, references, nullptr);
  out["file"] = other_path;
  if (found.empty()) return out;
  nlohmann::json regions = nlohmann::json::object();
  for (const ImageRegion& r : found) regions[r.name] = distance_json(render, other, references, &r.mask);
  out["regions"] = regions;
  return out;
}

}  // namespace brt
