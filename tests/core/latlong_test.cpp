// The lat-long parameterisation: exact solid angles and consistent pixel lookup.
#include "core/sphere/latlong.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

// The locator (no acos or atan2) against pixel_of: the same pixel for random directions
// (each lookup starting far from the last: the guess), a sweep of neighbouring directions
// such as camera rays (starting from the last answer), pixel centres, the poles and both
// sides of the phi = 0 seam; on edges and corners themselves, where rounding decides, a
// pixel touching the corner.
TEST(LatLong, LocatorFindsPixelOfsPixel) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  for (const LatLongGrid grid :
       {LatLongGrid{1, 1}, LatLongGrid{2, 1}, LatLongGrid{3, 2}, LatLongGrid{5, 4}, LatLongGrid{64, 32},
        LatLongGrid{256, 128}, LatLongGrid{7, 1000}, LatLongGrid{4096, 2048}}) {
    const LatLongLocator locator(grid);
    auto same = [&](Vec3 w) {
      int x = -1, y = -1, px = -1, py = -1;
      locator.pixel_of(w, x, y);
      grid.pixel_of(w, px, py);
      return x == px && y == py;
    };
    int differ = 0;
    for (int i = 0; i < 100000; ++i) differ += !same(normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)}));
    for (int i = 0; i < 100000; ++i)  // rows of a camera's rays, crossing the seam and the zenith
      differ += !same(normalized(Vec3{std::cos(1e-4 * i), 0.2 + 1e-3 * (i % 1000), std::sin(1e-4 * i)}));
    for (int y = 0; y < grid.height; ++y)
      for (int x = 0; x < std::min(grid.width, 64); ++x) differ += !same(grid.direction(x, y));
    for (const Vec3 w : {Vec3{0, 1, 0}, Vec3{0, -1, 0}, normalized(Vec3{1, 0.3, 1e-12}),
                         normalized(Vec3{1, 0.3, -1e-12}), normalized(Vec3{1, -0.7, -1e-15}), Vec3{-1, 0, 0}})
      differ += !same(w);
    EXPECT_EQ(differ, 0) << grid.width << " x " << grid.height;
    int far = 0;
    for (int y = 0; y <= grid.height; y += std::max(1, grid.height / 64))
      for (int x = 0; x <= grid.width; x += std::max(1, grid.width / 64)) {
        const Vec3 w = spherical_direction(M_PI * y / grid.height, 2 * M_PI * x / grid.width);
        int lx = -1, ly = -1;
        locator.pixel_of(w, lx, ly);
        const int dx = std::abs(lx - x % grid.width);
        const bool pole = y == 0 || y == grid.height;  // where every column meets
        far += (!pole && std::min(dx, grid.width - dx) > 1) || std::abs(ly - y) > 1 || ly < 0 || ly >= grid.height;
      }
    EXPECT_EQ(far, 0) << grid.width << " x " << grid.height;
  }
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
