// The procedural sky: the sun where asked, with the energy of its disc, finite and
// non-negative everywhere, and bad options refused.
#include "compressor/sky/sky_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sphere/latlong.h"

namespace brt {
namespace {

TEST(Sky, SunIsWhereAskedAndCarriesTheDiscEnergy) {
  SkyOptions options;
  options.sun_elevation_deg = 40;
  options.sun_azimuth_deg = 200;
  options.width = 1024;
  options.height = 512;
  options.sun_radius_deg = 1.0;
  const Image sky = make_sky(options);
  const LatLongGrid grid{sky.width, sky.height};
  const Vec3 sun = sun_direction(options);
  EXPECT_NEAR(sun.y, std::sin(40 * M_PI / 180), 1e-12);
  // Brightest pixel is the sun's pixel.
  std::size_t best = 0;
  for (std::size_t i = 0; i < sky.rgb.size(); i += 3)
    if (sky.rgb[i] > sky.rgb[best]) best = i;
  int sx = 0, sy = 0;
  grid.pixel_of(sun, sx, sy);
  // Every fully covered pixel is equally bright: the first one found is within the disc.
  const double radius_pixels = options.sun_radius_deg / 180.0 * sky.height;
  EXPECT_LE(std::abs(static_cast<int>(best / 3 / sky.width) - sy), radius_pixels + 1);
  EXPECT_LE(std::abs(static_cast<int>(best / 3 % sky.width) - sx), radius_pixels / std::sin(50 * M_PI / 180) + 1);
  EXPECT_NEAR(sky.rgb[best], options.sun_radiance, 1e-3 * options.sun_radiance);
  // Excess energy near the sun = disc radiance x disc solid angle (the sky it hides is
  // negligible next to 1e5).
  double excess = 0;
  for (int y = 0; y < sky.height; ++y)
    for (int x = 0; x < sky.width; ++x)
      if (sky.at(x, y).r > 1000) excess += grid.solid_angle(y) * sky.at(x, y).r;
  const double disc = 2 * M_PI * (1 - std::cos(options.sun_radius_deg * M_PI / 180));
  EXPECT_NEAR(excess, options.sun_radiance * disc, 0.03 * options.sun_radiance * disc);
}

TEST(Sky, FiniteNonNegativeAndSunEnergyKeptAtAnyResolution) {
  // Even when the disc is far smaller than a pixel, its energy (the difference to the same
  // sky without a sun) is disc radiance x disc solid angle, less the sky it covers.
  SkyOptions options;
  options.width = 256;
  options.height = 128;
  for (double elevation : {0.0, 5.0, 45.0, 90.0})
    for (double turbidity : {1.7, 3.0, 10.0}) {
      options.sun_elevation_deg = elevation;
      options.turbidity = turbidity;
      options.sun_radiance = 1e5;
      const Image sky = make_sky(options);
      for (float v : sky.rgb) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0);
      }
      options.sun_radiance = 0;
      const Image no_sun = make_sky(options);
      const LatLongGrid grid{sky.width, sky.height};
      double excess = 0;
      for (int y = 0; y < sky.height; ++y)
        for (int x = 0; x < sky.width; ++x) excess += grid.solid_angle(y) * (sky.at(x, y).r - no_sun.at(x, y).r);
      const double disc = 2 * M_PI * (1 - std::cos(options.sun_radius_deg * M_PI / 180));
      EXPECT_NEAR(excess, 1e5 * disc, 0.03 * 1e5 * disc) << "elevation " << elevation;
    }
}

TEST(Sky, BrighterTowardsTheSun) {
  SkyOptions options;
  options.width = 256;
  options.height = 128;
  const Image sky = make_sky(options);
  const LatLongGrid grid{sky.width, sky.height};
  const Vec3 sun = sun_direction(options);
  int x = 0, y = 0;
  grid.pixel_of(normalized(sun + Vec3{0.1, 0.1, 0}), x, y);
  const double near_sun = luminance(sky.at(x, y));
  grid.pixel_of(normalized(Vec3{-sun.x, sun.y, -sun.z}), x, y);
  EXPECT_GT(near_sun, 2 * luminance(sky.at(x, y)));
}

// The CIE overcast sky: L(theta) = L_z (1 + 2 cos theta) / 3, so the horizon is a third of
// the zenith, and the irradiance of a horizontal surface is the closed form 7 pi L_z / 9
// (by quadrature over the pixels); a lamp adds its disc's energy.
TEST(Sky, OvercastIsTheCieDistributionAndLampsCarryTheirDiscsEnergy) {
  SkyOptions options;
  options.overcast = true;
  options.overcast_zenith = 3;
  options.width = 512;
  options.height = 256;
  const Image sky = make_sky(options);
  const LatLongGrid grid{sky.width, sky.height};
  double irradiance = 0;
  for (int y = 0; y < sky.height; ++y)
    for (int x = 0; x < sky.width; ++x) {
      const Vec3 w = grid.direction(x, y);
      if (w.y > 0) {
        EXPECT_NEAR(sky.at(x, y).g, 3 * (1 + 2 * w.y) / 3, 1e-5);
        irradiance += sky.at(x, y).g * w.y * grid.solid_angle(y);
      }
    }
  // Integral over the upper hemisphere of L_z (1 + 2 cos) / 3 cos = L_z (pi + 4 pi / 3) / 3.
  EXPECT_NEAR(irradiance, 3 * 7 * M_PI / 9, 2e-3 * irradiance);
  options.lamps = {{30, 120, 1.0, 5e4}};
  const Image lit = make_sky(options);
  double excess = 0;
  for (int y = 0; y < sky.height; ++y)
    for (int x = 0; x < sky.width; ++x) excess += grid.solid_angle(y) * (lit.at(x, y).r - sky.at(x, y).r);
  const double disc = 2 * M_PI * (1 - std::cos(M_PI / 180));
  EXPECT_NEAR(excess, 5e4 * disc, 0.01 * 5e4 * disc);
  options.lamps = {{30, 120, 0, 5e4}};
  EXPECT_THROW(check_sky_options(options), std::runtime_error);
}

TEST(Sky, RefusesOptionsOutOfRange) {
  SkyOptions options;
  options.sun_elevation_deg = -5;
  EXPECT_THROW(check_sky_options(options), std::runtime_error);
  options = {};
  options.turbidity = 20;
  EXPECT_THROW(check_sky_options(options), std::runtime_error);
  options = {};
  options.width = 100;
  options.height = 30;
  EXPECT_THROW(check_sky_options(options), std::runtime_error);
}

}  // namespace
}  // namespace brt
