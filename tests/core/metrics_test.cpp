// Image error measures: known values, and NaN (never a plausible number) when either image
// holds a non-finite value.
#include "core/image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/image/regions.h"
#include "core/math/random.h"

namespace brt {
namespace {

Image filled(float value) {
  Image image(4, 2);
  for (float& v : image.rgb) v = value;
  return image;
}

TEST(ImageMetrics, KnownValues) {
  const ImageError e = compare_images(filled(1.5f), filled(2.0f));
  EXPECT_DOUBLE_EQ(e.rmse, 0.5);
  EXPECT_DOUBLE_EQ(e.relative, 0.25);
  EXPECT_NEAR(e.psnr, 20 * std::log10(2.0 / 0.5), 1e-12);  // the reference's peak over RMSE
  EXPECT_EQ(compare_images(filled(2.0f), filled(2.0f)).relative, 0.0);
}

TEST(ImageMetrics, NonFiniteInputGivesNaN) {
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Image image = filled(1.0f);
    image.rgb[5] = bad;
    for (const ImageError& e : {compare_images(image, filled(1.0f)), compare_images(filled(1.0f), image)}) {
      EXPECT_TRUE(std::isnan(e.rmse));
      EXPECT_TRUE(std::isnan(e.psnr));
      EXPECT_TRUE(std::isnan(e.relative));
    }
  }
}

// A render 10 % too bright everywhere against two noisy references of the truth (noise of
// 30 % of the signal's RMS, independent): the noise-free error is the 10 % (to the
// estimate's spread over 300000 values), the plain error sqrt((0.1^2 + 0.3^2) / (1 + 0.3^2))
// (the noise is in the reference's norm too), and the reference noise the 30 %. Near 0 the
// estimate of the square is what is unbiased: its root is not.
TEST(ImageMetrics, NoiseFreeErrorIsTheErrorAgainstTheConvergedImage) {
  const int w = 400, h = 250;
  Image truth(w, h), render(w, h), g1(w, h), g2(w, h);
  SplitMix64 random{7};
  double power = 0;
  for (std::size_t i = 0; i < truth.rgb.size(); ++i) {
    truth.rgb[i] = static_cast<float>(0.5 + random.uniform());
    power += double(truth.rgb[i]) * truth.rgb[i];
  }
  const double rms = std::sqrt(power / truth.rgb.size()), sigma = 0.3 * rms;
  auto gaussian = [&] {  // Box-Muller
    const double u1 = 1 - random.uniform(), u2 = random.uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  };
  for (std::size_t i = 0; i < truth.rgb.size(); ++i) {
    render.rgb[i] = 1.1f * truth.rgb[i];
    g1.rgb[i] = static_cast<float>(truth.rgb[i] + sigma * gaussian());
    g2.rgb[i] = static_cast<float>(truth.rgb[i] + sigma * gaussian());
  }
  const NoiseFreeError e = noise_free_error(render, g1, g2);
  EXPECT_NEAR(e.relative, 0.1, 0.004);
  EXPECT_NEAR(e.reference_noise, 0.3, 0.003);
  EXPECT_EQ(e.pixels, std::size_t(w * h));
  EXPECT_NEAR(compare_images(render, g1).relative, std::sqrt(0.1 / 1.09), 0.004);
  // The references themselves: as good as the truth, whatever their noise.
  EXPECT_NEAR(noise_free_error(truth, g1, g2).squared, 0.0, 1e-3);
  // Over a mask: the top half only, where the render is exact.
  std::vector<bool> top(std::size_t(w) * h, false);
  for (int y = 0; y < h / 2; ++y)
    for (int x = 0; x < w; ++x) {
      top[std::size_t(y) * w + x] = true;
      render.set(x, y, truth.at(x, y));
    }
  EXPECT_NEAR(noise_free_error(render, g1, g2, &top).squared, 0.0, 1e-3);
  EXPECT_EQ(noise_free_error(render, g1, g2, &top).pixels, std::size_t(w * h / 2));
}

// Regions of a 6 x 4 image: object 0 left of x = 3, object 1 ("ground") right of it; the
// band is the two columns at the edge; one dark ground pixel is the shadow.
TEST(ImageRegions, SilhouetteBandObjectsWithoutItAndTheGroundsShadow) {
  const int w = 6, h = 4;
  std::vector<float> ids(w * h);
  Image reference(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      ids[std::size_t(y * w + x)] = x < 3 ? 0.0f : 1.0f;
      reference.set(x, y, {1, 1, 1});
    }
  reference.set(5, 0, {0.1, 0.1, 0.1});
  const std::vector<ImageRegion> regions = image_regions(ids, w, h, {"bunny", "ground"}, reference);
  ASSERT_EQ(regions.size(), 4u);
  EXPECT_EQ(regions[0].name, "silhouette");
  EXPECT_EQ(regions[0].pixels, 8u);
  for (int y = 0; y < h; ++y)
    EXPECT_TRUE(regions[0].mask[std::size_t(y * w + 2)] && regions[0].mask[std::size_t(y * w + 3)]);
  EXPECT_EQ(regions[1].name, "bunny");
  EXPECT_EQ(regions[1].pixels, 8u);
  EXPECT_EQ(regions[2].name, "ground");
  EXPECT_EQ(regions[2].pixels, 8u);
  EXPECT_EQ(regions[3].name, "shadow");
  EXPECT_EQ(regions[3].pixels, 1u);
  EXPECT_TRUE(regions[3].mask[5]);
}

}  // namespace
}  // namespace brt
