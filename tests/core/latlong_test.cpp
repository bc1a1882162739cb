// The lat-long parameterisation: exact solid angles and consistent pixel lookup.
#include "core/sphere/latlong.h"

#include <gtest/gtest.h>

#include <cmath>

namespace brt {
namespace {

TEST(LatLong, SolidAnglesSumToTheSphereAndMatchTheirRows) {
  for (const int height : {2, 7, 64, 1000}) {
    const LatLongGrid grid{2 * height, height};
    double total = 0;
    for (int y = 0; y < height; ++y) {
      total += grid.solid_angle(y) * grid.width;
      const double top = M_PI * y / height, bottom = M_PI * (y + 1) / height;
      EXPECT_NEAR(grid.solid_angle(y), (std::cos(top) - std::cos(bottom)) * 2 * M_PI / grid.width, 1e-15);
    }
    EXPECT_NEAR(total, 4 * M_PI, 1e-12);
  }
}

TEST(LatLong, PixelLookupInvertsPixelDirections) {
  const LatLongGrid grid{64, 32};
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      int px = -1, py = -1;
      const Vec3 w = grid.direction(x, y);
      EXPECT_NEAR(length(w), 1.0, 1e-15);
      grid.pixel_of(w, px, py);
      EXPECT_EQ(px, x);
      EXPECT_EQ(py, y);
    }
  int x = -1, y = -1;
  grid.pixel_of({0, 1, 0}, x, y);
  EXPECT_EQ(y, 0);  // +Y is the zenith, row 0
  grid.pixel_of({0, -1, 0}, x, y);
  EXPECT_EQ(y, grid.height - 1);
}

TEST(LatLong, RelativeErrorOfMaps) {
  Image a(8, 4), b(8, 4);
  EXPECT_EQ(latlong_relative_l2_error(a, b), 0.0);  // both black
  for (float& v : a.rgb) v = 2.0f;
  EXPECT_DOUBLE_EQ(latlong_relative_l2_error(a, b), 1.0);
  for (float& v : b.rgb) v = 1.0f;
  EXPECT_NEAR(latlong_relative_l2_error(a, b), 0.5, 1e-12);
  EXPECT_NEAR(latlong_squared_norm(a), 4 * M_PI * 4.0 * 3, 1e-9);
}

}  // namespace
}  // namespace brt
