#include "core/image/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/util/error.h"

namespace brt {
namespace {

void check_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("image is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but the reference is " +
                std::to_string(b.width) + "x" + std::to_string(b.height));
}

}  // namespace

ImageError compare_images(const Image& image, const Image& reference) {
  check_same_size(image, reference);
  double diff2 = 0, ref2 = 0, peak = 0;
  for (std::size_t i = 0; i < image.rgb.size(); ++i) {
    const double d = static_cast<double>(image.rgb[i]) - reference.rgb[i];
    diff2 += d * d;
    ref2 += static_cast<double>(reference.rgb[i]) * reference.rgb[i];
    peak = std::max(peak, static_cast<double>(reference.rgb[i]));
  }
  ImageError e;
  // A non-finite pixel on either side makes every measure NaN, never a plausible number.
  if (!std::isfinite(diff2) || !std::isfinite(ref2)) {
    e.rmse = e.psnr = e.relative = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  e.rmse = std::sqrt(diff2 / static_cast<double>(std::max<std::size_t>(1, image.rgb.size())));
  e.psnr = e.rmse > 0 ? 20 * std::log10(peak / e.rmse) : std::numeric_limits<double>::infinity();
  e.relative = ref2 > 0 ? std::sqrt(diff2 / ref2) : (diff2 > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  return e;
}

NoiseFreeError noise_free_error(const Image& image, const Image& g1, const Image& g2, const std::vector<bool>* mask) {
  check_same_size(image, g1);
  check_same_size(image, g2);
  double cross = 0, power = 0, spread = 0;
  NoiseFreeError e;
  for (std::size_t p = 0; p < image.rgb.size() / 3; ++p) {
    if (mask && !(*mask)[p]) continue;
    ++e.pixels;
    for (std::size_t c = 3 * p; c < 3 * p + 3; ++c) {
      const double a = image.rgb[c], r1 = g1.rgb[c], r2 = g2.rgb[c];
      cross += (a - r1) * (a - r2);
      power += r1 * r2;
      spread += (r1 - r2) * (r1 - r2);
    }
  }
  if (!std::isfinite(cross + power + spread) || e.pixels == 0 || !(power > 0)) {
    e.relative = e.squared = e.reference_noise = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  e.squared = cross / power;
  e.relative = std::sqrt(std::max(0.0, e.squared));
  e.reference_noise = std::sqrt(spread / 2 / power);
  return e;
}

Image error_image(const Image& image, const Image& reference) {
  check_same_size(image, reference);
  Image out(image.width, image.height);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) out.rgb[i] = std::fabs(image.rgb[i] - reference.rgb[i]);
  return out;
}

}  // namespace brt
