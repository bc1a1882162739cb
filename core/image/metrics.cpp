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

Image error_image(const Image& image, const Image& reference) {
  check_same_size(image, reference);
  Image out(image.width, image.height);
  for (std::size_t i = 0; i < image.rgb.size(); ++i) out.rgb[i] = std::fabs(image.rgb[i] - reference.rgb[i]);
  return out;
}

}  // namespace brt
