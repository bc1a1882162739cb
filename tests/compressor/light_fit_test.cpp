// The lighting fit of lat-long maps: known lobes recovered, constant and black maps, energy
// kept, the quality measures against independent quadrature, and the same weights at any
// thread count.
#include "compressor/light/light_fit.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "compressor/light/light_quality.h"
#include "compressor/light/lobe_weights.h"
#include "compressor/light/refine.h"
#include "core/math/constants.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"

namespace brt {
namespace {

Image constant_map(int width, int height, Rgb value) {
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.set(x, y, value);
  return image;
}

TEST(UniformFit, RecoversAMapMadeOfItsOwnLobes) {
  LobeSet truth = uniform_lobes(2);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (Lobe& l : truth) l.weight = {u(rng), 2 * u(rng), 0.5 * u(rng)};
  const Image map = render_latlong(truth, 512, 256);
  LightFitOptions options;
  options.set_size = 162;
  options.free = 0;
  const LightFit fit = fit_lighting(map, options);
  EXPECT_LT(fit.uniform_quality.l2, 1e-3);
  EXPECT_LT(latlong_relative_l2_error(map, render_latlong(fit.uniform, 512, 256)), 1e-3);
}

TEST(UniformFit, ConstantMap) {
  const Image map = constant_map(256, 128, {2.0, 1.0, 0.5});
  LightFitOptions options;
  options.free = 0;
  const LightFit fit = fit_lighting(map, options);
  EXPECT_LT(fit.uniform_quality.l2, 1e-2);
  // The fitted function keeps the map's total exactly: 4 pi times the constant.
  EXPECT_NEAR(integrate(fit.uniform).r, 4 * M_PI * 2.0, 1e-8 * 4 * M_PI * 2.0);
  EXPECT_NEAR(integrate(fit.uniform).b, 4 * M_PI * 0.5, 1e-8 * 4 * M_PI * 0.5);
  EXPECT_NEAR(fit.uniform_quality.energy_ratio, 1.0, 1e-8);
  // A constant's irradiance is pi times it at every normal.
  EXPECT_LT(fit.uniform_quality.irradiance_error, 1e-2);
  // Spherical harmonics represent a constant exactly; what remains is the pixel-centre
  // quadrature's leakage into higher even zonal bands.
  EXPECT_LT(fit.sh.quality.l2, 1e-3);
  EXPECT_NEAR(fit.sh.quality.energy_ratio, 1.0, 1e-6);
  EXPECT_LT(fit.sh.quality.irradiance_error, 1e-4);
}

TEST(UniformFit, BlackMapGivesZeroWeights) {
  const Image map(128, 64);
  LightFitOptions options;
  options.set_size = 42;
  options.free = 8;
  const LightFit fit = fit_lighting(map, options);
  for (const Lobe& l : fit.uniform) EXPECT_EQ(sum_of_squares(l.weight), 0.0);
  ASSERT_EQ(fit.lobes.size(), 50u);
  for (const Lobe& l : fit.lobes) {
    EXPECT_EQ(sum_of_squares(l.weight), 0.0);
    EXPECT_TRUE(std::isfinite(l.bandwidth));
  }
  EXPECT_EQ(fit.quality.l2, 0.0);
  EXPECT_EQ(fit.quality.irradiance_error, 0.0);
  EXPECT_EQ(fit.quality.energy_ratio, 1.0);
}

TEST(UniformFit, RefusesSizesThatAreNoIcosphereLevel) {
  LightFitOptions options;
  options.set_size = 100;
  EXPECT_THROW(fit_lighting(Image(16, 8), options), std::runtime_error);
  options.set_size = 42;
  options.free = 43;
  EXPECT_THROW(fit_lighting(Image(16, 8), options), std::runtime_error);
}

TEST(UniformFit, SameWeightsAtAnyThreadCount) {
  LobeSet truth = {{normalized({1, 2, 0.5}), 300, {10, 20, 30}}, {{0, 1, 0}, 3, {1, 1, 1}}};
  const Image map = render_latlong(truth, 256, 128);
  omp_set_num_threads(1);
  const LobeSet one = fit_lobe_weights(map, uniform_lobes(3));
  omp_set_num_threads(2);
  const LobeSet two = fit_lobe_weights(map, uniform_lobes(3));
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].weight.r, two[k].weight.r);
    EXPECT_EQ(one[k].weight.b, two[k].weight.b);
  }
}

// The quality measures: for a map made of known lobes, the analytic irradiance and glossy
// convolutions of those lobes agree with pixel quadrature of the map, and the map's own SH
// projection agrees with both for a smooth map.
TEST(LightQuality, AnalyticConvolutionsMatchPixelQuadrature) {
  const LobeSet truth = {{normalized({0.2, 1, 0.3}), 8, {3, 2, 1}}, {normalized({-1, 0.1, 0.4}), 40, {1, 1, 2}}};
  const Image map = render_latlong_average(truth, 1024, 512);
  const LightingReference reference(map);
  const LightingQuality exact = reference.of_lobes(truth);
  EXPECT_LT(exact.l2, 1e-9);
  EXPECT_NEAR(exact.energy_ratio, 1.0, 1e-4);
  EXPECT_LT(exact.irradiance_error, 1e-4);
  EXPECT_LT(exact.glossy_error, 1e-4);
  const LightingQuality sh = reference.of_sh(sh_project_latlong(map, 20));
  EXPECT_LT(sh.irradiance_error, 1e-4);  // irradiance is nearly all in bands 0..2
  EXPECT_LT(sh.glossy_error, 2e-2);
  EXPECT_NEAR(sh.energy_ratio, 1.0, 1e-6);
  // A fit that is off by a known factor: every measure sees exactly that factor.
  LobeSet brighter = truth;
  for (Lobe& l : brighter) l.weight = 1.1 * l.weight;
  const LightingQuality off = reference.of_lobes(brighter);
  EXPECT_NEAR(off.energy_ratio, 1.1, 1e-4);
  EXPECT_NEAR(off.irradiance_error, 0.1, 1e-4);
  EXPECT_NEAR(off.glossy_error, 0.1, 1e-4);
  EXPECT_NEAR(off.l2, 0.1, 1e-6);
}

// A sky with a sun of radiance 1e5 (a lobe of bandwidth 5e4, narrower than a pixel, stored
// as pixel averages): the uniform set alone cannot localise it, the hybrid takes it with
// free lobes (Ceres-fitted, then pixel lobes where lobes were left without energy); both
// keep the energy exactly.
TEST(LightFit, HybridKeepsTheSunsEnergyAndItsIrradiance) {
  const Vec3 sun = normalized({0.3, 0.6, -0.5});
  Image map = render_latlong_average({{sun, 5e4, {1e5, 0.9e5, 0.8e5}}}, 512, 256);
  const LatLongGrid grid{map.width, map.height};
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const double sky = grid.direction(x, y).y > 0 ? 0.5 + 0.3 * grid.direction(x, y).x : 0.1;
      map.set(x, y, map.at(x, y) + Rgb{sky, sky, 1.2 * sky});
    }
  LightFitOptions options;
  options.set_size = 642;
  options.free = 16;
  const LightFit fit = fit_lighting(map, options);
  ASSERT_EQ(fit.lobes.size(), 658u);
  for (const Lobe& l : fit.lobes) {
    ASSERT_TRUE(std::isfinite(l.weight.r) && std::isfinite(l.bandwidth));
    ASSERT_GE(std::min({l.weight.r, l.weight.g, l.weight.b}), 0);
  }
  for (const LightingQuality& q : {fit.uniform_quality, fit.quality}) EXPECT_NEAR(q.energy_ratio, 1.0, 1e-6);
  // The uniform set alone smears the sun over its lobes' width; the hybrid localises it
  // and meets the targets of the light report (measured: L2 0.020, irradiance 0.0071,
  // glossy 0.013; uniform 0.996, 0.166, 0.472; SH L=25 0.989, 0.0033, 0.032).
  EXPECT_GT(fit.uniform_quality.l2, 0.9);
  EXPECT_LT(fit.quality.l2, 0.2 * fit.sh.quality.l2);
  EXPECT_LT(fit.quality.irradiance_error, 0.01);
  EXPECT_LT(fit.quality.glossy_error, 2 * fit.sh.quality.glossy_error);
  // The sun's energy sits in free lobes within a pixel or two of it.
  double near_sun = 0;
  for (auto it = fit.lobes.end() - 16; it != fit.lobes.end(); ++it)
    if (angle_between(it->centre, sun) < 0.03) near_sun += it->weight.r * gaussian_srbf_integral(it->bandwidth);
  const double sun_energy = 1e5 * gaussian_srbf_integral(5e4);
  EXPECT_NEAR(near_sun, sun_energy, 0.02 * sun_energy);
}

// A low sun of 1 degree radius on a 256 x 128 map covers a few pixels, each its disc's
// average over the pixel (as `brt-compress sky` draws it). Fitted by Ceres, a lobe about a
// pixel wide is judged at pixel centres and took 11 % too much energy from the sky around
// it; as pixel lobes (step 0) the sun keeps its pixels' energy and the sky its own.
TEST(LightFit, ASunOfAFewPixelsKeepsItsEnergyApartFromTheSky) {
  const double elevation = 12 * kPi / 180, radius = 1 * kPi / 180;
  const Vec3 sun{std::cos(elevation) * std::cos(4.2), std::sin(elevation), std::cos(elevation) * std::sin(4.2)};
  Image map(256, 128);
  const LatLongGrid grid{map.width, map.height};
  double sun_energy = 0, sky_energy = 0;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const Vec3 d = grid.direction(x, y);
      const double sky = d.y > 0 ? 4 + 3 * d.x : 1;
      int inside = 0;  // of 16 x 16 sub-cells, those in the disc
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
          const double theta = kPi * (y + (j + 0.5) / 16) / map.height, phi = 2 * kPi * (x + (i + 0.5) / 16) / map.width;
          if (angle_between(spherical_direction(theta, phi), sun) < radius) ++inside;
        }
      const double disc = 9e4 * inside / 256.0;
      map.set(x, y, {sky + disc, sky + disc, sky + disc});
      sun_energy += disc * grid.solid_angle(y);
      sky_energy += sky * grid.solid_angle(y);
    }
  LightFitOptions options;
  options.set_size = 642;
  options.free = 16;
  const LightFit fit = fit_lighting(map, options);
  EXPECT_GT(fit.sharp_pixels, 0);
  double near_sun = 0, elsewhere = 0;
  for (const Lobe& l : fit.lobes)
    (angle_between(l.centre, sun) < 4 * radius && l.bandwidth > 1000 ? near_sun : elsewhere) +=
        l.weight.r * gaussian_srbf_integral(l.bandwidth);
  EXPECT_NEAR(near_sun, sun_energy, 0.01 * sun_energy);
  EXPECT_NEAR(elsewhere, sky_energy, 0.03 * sky_energy);
  EXPECT_LT(fit.quality.irradiance_error, 0.01);
}

}  // namespace
}  // namespace brt
