#include "core/image/regions.h"

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

constexpr double kShadowLevel = 0.7;     // of the unshadowed level
constexpr double kUnshadowedRank = 0.9;  // the percentile taken as the unshadowed level

int id_at(const std::vector<float>& ids, int width, int x, int y) {
  return static_cast<int>(std::lround(ids[std::size_t(y) * width + x]));
}

std::vector<bool> silhouette_band(const std::vector<float>& ids, int width, int height) {
  std::vector<bool> band(ids.size(), false);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int own = id_at(ids, width, x, y);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < width && ny < height && id_at(ids, width, nx, ny) != own)
            band[std::size_t(y) * width + x] = true;
        }
    }
  return band;
}

ImageRegion region(std::string name, std::vector<bool> mask) {
  const std::size_t pixels = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), true));
  return {std::move(name), std::move(mask), pixels};
}

}  // namespace

std::vector<ImageRegion> image_regions(const std::vector<float>& ids, int width, int height,
                                       const std::vector<std::string>& names, const Image& reference) {
  std::vector<ImageRegion> out;
  const std::vector<bool> band = silhouette_band(ids, width, height);
  out.push_back(region("silhouette", band));
  std::vector<bool> ground(ids.size(), false);
  for (std::size_t o = 0; o < names.size(); ++o) {
    std::vector<bool> mask(ids.size(), false);
    for (std::size_t p = 0; p < ids.size(); ++p) mask[p] = !band[p] && std::lround(ids[p]) == static_cast<long>(o);
    if (names[o] == "ground")
      for (std::size_t p = 0; p < ids.size(); ++p) ground[p] = ground[p] || mask[p];
    out.push_back(region(names[o], std::move(mask)));
  }
  std::vector<double> levels;
  for (std::size_t p = 0; p < ids.size(); ++p)
    if (ground[p]) levels.push_back(luminance(reference.at(int(p % width), int(p / width))));
  if (!levels.empty()) {
    const auto rank = levels.begin() + static_cast<std::ptrdiff_t>(kUnshadowedRank * double(levels.size() - 1));
    std::nth_element(levels.begin(), rank, levels.end());
    const double unshadowed = *rank;
    std::vector<bool> shadow(ids.size(), false);
    for (std::size_t p = 0; p < ids.size(); ++p)
      shadow[p] = ground[p] && luminance(reference.at(int(p % width), int(p / width))) < kShadowLevel * unshadowed;
    out.push_back(region("shadow", std::move(shadow)));
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const ImageRegion& r) { return r.pixels == 0; }), out.end());
  return out;
}

}  // namespace brt
