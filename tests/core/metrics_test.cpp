// Image error measures: known values, and NaN (never a plausible number) when either image
// holds a non-finite value.
#include "core/image/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace brt
