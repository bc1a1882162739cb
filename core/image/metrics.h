#pragma once
// Comparing a render with a reference image, over all pixels and RGB channels.
#include <cstddef>
#include <vector>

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

// The relative error against the converged image, from two independent references g1 and
// g2 of it (renders at different seeds): with a, g1 and g2 independent,
// E[(a - g1)(a - g2)] = (a - g)^2 and E[g1 g2] = g^2, so
//   squared = sum (a - g1)(a - g2) / sum g1 g2
// is unbiased for |a - g|^2 / |g|^2, free of the references' noise. It can come out below
// 0 for an image nearer g than the references resolve: `relative` is then 0 and `squared`
// keeps the sign. `reference_noise` is the relative error one reference alone has,
// sqrt(sum (g1 - g2)^2 / 2 / sum g1 g2). Over the pixels where `mask` is set (all without
// one); NaN for a non-finite input or an empty mask.
struct NoiseFreeError {
  double relative = 0, squared = 0, reference_noise = 0;
  std::size_t pixels = 0;
};
NoiseFreeError noise_free_error(const Image& image, const Image& g1, const Image& g2,
                                const std::vector<bool>* mask = nullptr);
// |image - reference| per pixel and channel.
Image error_image(const Image& image, const Image& reference);

}  // namespace brt
