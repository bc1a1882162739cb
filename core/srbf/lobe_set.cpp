#include "core/srbf/lobe_set.h"

#include <algorithm>
#include <cmath>

#include "core/math/constants.h"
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
  s.first_row = std::max(0, static_cast<int>(std::floor((theta - angle) / kPi * height)) - 1);
  s.last_row = std::min(height - 1, static_cast<int>(std::ceil((theta + angle) / kPi * height)) + 1);
  const double chord = 2.0 * std::sin(0.5 * angle);
  s.max_chord_squared = angle >= kPi ? 5.0 : chord * chord;  // 5 > 4: every direction
  return s;
}

int lobe_subsamples(double bandwidth, int height) {
  // A lobe of width 1 / sqrt(lambda) of two pixels or more is smooth at pixel scale: the
  // pixel centre is its average. Narrower ones get sub-cells of at most a quarter of their
  // width, which keeps the midpoint rule's error of their integral below ~1e-3, at the
  // poles too.
  const double pixels_per_width = (kPi / height) * std::sqrt(bandwidth);
  if (pixels_per_width <= 0.5) return 1;
  const double n = std::ceil(4 * pixels_per_width);
  return static_cast<int>(std::min(n, 32.0));
}

std::vector<LobePixel> lobe_pixel_averages(const Lobe& lobe, int width, int height) {
  const LatLongGrid grid{width, height};
  const LobeSupport support = lobe_support(lobe, height);
  const int n = lobe_subsamples(lobe.bandwidth, height);
  // A pixel counts when any part of it can be within the support: its centre within the
  // support angle plus 1.5 pixel heights (more than a pixel's half-diagonal).
  const double reach = gaussian_srbf_support_angle(lobe.bandwidth, kLobeCutoff) + 1.5 * kPi / height;
  std::vector<LobePixel> out;
  for (int y = support.first_row; y <= support.last_row; ++y) {
    const double z_top = std::cos(kPi * y / height), z_bottom = std::cos(kPi * (y + 1) / height);
    for (int x = 0; x < width; ++x) {
      if (reach < kPi && angle_between(grid.direction(x, y), lobe.centre) > reach) continue;
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const double z = z_top + (i + 0.5) / n * (z_bottom - z_top), r = std::sqrt(std::max(0.0, 1 - z * z));
        for (int j = 0; j < n; ++j) {
          const double phi = kTwoPi * (x + (j + 0.5) / n) / width;
          sum += gaussian_srbf({r * std::cos(phi), z, r * std::sin(phi)}, lobe.centre, lobe.bandwidth);
        }
      }
      if (sum > 0) out.push_back({x, y, sum / (n * n)});
    }
  }
  return out;
}

Image render_latlong_average(const LobeSet& lobes, int width, int height) {
  LobeSet wide, narrow;
  for (const Lobe& lobe : lobes) (lobe_subsamples(lobe.bandwidth, height) == 1 ? wide : narrow).push_back(lobe);
  Image image = render_latlong(wide, width, height);
  // Narrow lobes touch few pixels: added one after the other, in index order.
  for (const Lobe& lobe : narrow)
    for (const LobePixel& p : lobe_pixel_averages(lobe, width, height))
      image.set(p.x, p.y, image.at(p.x, p.y) + p.average * lobe.weight);
  return image;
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
