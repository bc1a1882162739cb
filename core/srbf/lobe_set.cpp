#include "core/srbf/lobe_set.h"

#include <algorithm>
#include <cmath>

#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"

namespace brt {

Rgb evaluate(const LobeSet& lobes, Vec3 w) {
  Rgb sum;
  for (const Lobe& lobe : lobes) sum += gaussian_srbf(w, lobe.centre, lobe.bandwidth) * lobe.weight;
  return sum;
}

Rgb integrate(const LobeSet& lobes) {
  Rgb sum;
  for (const Lobe& lobe : lobes) sum += gaussian_srbf_integral(lobe.bandwidth) * lobe.weight;
  return sum;
}

LobeSet rotated(const LobeSet& lobes, const Rotation& rotation) {
  LobeSet out = lobes;
  for (Lobe& lobe : out) lobe.centre = rotation.apply(lobe.centre);
  return out;
}

LobeSupport lobe_support(const Lobe& lobe, int height) {
  const double angle = gaussian_srbf_support_angle(lobe.bandwidth, kLobeCutoff);
  const double theta = std::acos(std::clamp(lobe.centre.y, -1.0, 1.0));
  LobeSupport s;
  // One row of margin on each side absorbs rounding at the row boundaries.
  s.first_row = std::max(0, static_cast<int>(std::floor((theta - angle) / M_PI * height)) - 1);
  s.last_row = std::min(height - 1, static_cast<int>(std::ceil((theta + angle) / M_PI * height)) + 1);
  const double chord = 2.0 * std::sin(0.5 * angle);
  s.max_chord_squared = angle >= M_PI ? 5.0 : chord * chord;  // 5 > 4: every direction
  return s;
}

Image render_latlong(const LobeSet& lobes, int width, int height) {
  const LatLongGrid grid{width, height};
  std::vector<LobeSupport> support(lobes.size());
  for (std::size_t k = 0; k < lobes.size(); ++k) support[k] = lobe_support(lobes[k], height);
  Image image(width, height);
#pragma omp parallel for schedule(dynamic, 4)
  for (int y = 0; y < height; ++y) {
    std::vector<std::size_t> active;
    for (std::size_t k = 0; k < lobes.size(); ++k)
      if (support[k].first_row <= y && y <= support[k].last_row) active.push_back(k);
    for (int x = 0; x < width; ++x) {
      const Vec3 w = grid.direction(x, y);
      Rgb sum;
      for (const std::size_t k : active) {
        const double d2 = length_squared(w - lobes[k].centre);
        if (d2 > support[k].max_chord_squared) continue;
        sum += std::exp(-0.5 * lobes[k].bandwidth * d2) * lobes[k].weight;
      }
      image.set(x, y, sum);
    }
  }
  return image;
}

}  // namespace brt
