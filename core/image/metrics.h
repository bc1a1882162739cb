#pragma once
// Comparing a render with a reference image, over all pixels and RGB channels.
#include "core/image/image.h"

namespace brt {

struct ImageError {
  double rmse = 0;
  // 20 log10(peak / rmse) with peak the reference's largest channel value (HDR images
  // have no fixed white); infinite when the images are equal.
  double psnr = 0;
  // |image - reference|_2 / |reference|_2; 0 when both are black.
  double relative = 0;
};

// Throws brt::Error when the sizes differ (naming both).
ImageError compare_images(const Image& image, const Image& reference);
// |image - reference| per pixel and channel.
Image error_image(const Image& image, const Image& reference);

}  // namespace brt
