// The quadtree sample set: it preserves the map's integral and area, respects the budget,
// and keeps a lone bright pixel at full resolution.
#include "compressor/light/adaptive_samples.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sphere/latlong.h"

namespace brt {
namespace {

Image gradient_with_sun(int width, int height, int sun_x, int sun_y) {
  Image map(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) map.set(x, y, {1.0 + y * 0.01, 2.0, 0.5 + x * 0.001});
  map.set(sun_x, sun_y, {1e5, 1e5, 1e5});
  return map;
}

TEST(AdaptiveSamples, PreserveAreaAndIntegralWithinBudget) {
  const Image map = gradient_with_sun(256, 128, 70, 40);
  const LatLongGrid grid{256, 128};
  Rgb integral;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) integral += grid.solid_angle(y) * map.at(x, y);
  for (const int budget : {1, 32, 500, 4096}) {
    const std::vector<SphereSample> samples = adaptive_samples(map, budget);
    EXPECT_LE(static_cast<int>(samples.size()), std::max(budget, 32));  // 8 x 4 root blocks
    double area = 0;
    Rgb sum;
    for (const SphereSample& s : samples) {
      area += s.solid_angle;
      sum += s.solid_angle * s.value;
      EXPECT_NEAR(length(s.direction), 1.0, 1e-12);
    }
    EXPECT_NEAR(area, 4 * M_PI, 1e-9);
    EXPECT_NEAR(sum.r, integral.r, 1e-9 * integral.r);
    EXPECT_NEAR(sum.b, integral.b, 1e-9 * integral.b);
  }
}

TEST(AdaptiveSamples, LoneBrightPixelGetsItsOwnSample) {
  const Image map = gradient_with_sun(256, 128, 70, 40);
  const LatLongGrid grid{256, 128};
  const std::vector<SphereSample> samples = adaptive_samples(map, 200);
  int found = 0;
  for (const SphereSample& s : samples)
    if (s.value.r > 1e4) {
      ++found;
      EXPECT_NEAR(s.solid_angle, grid.solid_angle(40), 1e-15);
      EXPECT_LT(angle_between(s.direction, grid.direction(70, 40)), 1e-12);
    }
  EXPECT_EQ(found, 1);
}

TEST(AdaptiveSamples, ConstantMapStaysAtTheRoots) {
  Image map(256, 128);
  for (float& v : map.rgb) v = 3;
  EXPECT_EQ(adaptive_samples(map, 5000).size(), 32u);
}

}  // namespace
}  // namespace brt
