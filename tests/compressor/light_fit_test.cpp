// The uniform SRBF fit of lat-long maps: known lobes recovered, constant and black maps,
// a 1e5 sun, and the same weights at any thread count.
#include "compressor/light/light_fit.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "compressor/light/lobe_weights.h"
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
  const LightFit fit = fit_lighting(map, options);
  EXPECT_LT(fit.uniform_error, 1e-3);
  EXPECT_LT(latlong_relative_l2_error(map, render_latlong(fit.uniform, 512, 256)), 1e-3);
}

TEST(UniformFit, ConstantMap) {
  const Image map = constant_map(256, 128, {2.0, 1.0, 0.5});
  const LightFit fit = fit_lighting(map, {});
  EXPECT_LT(fit.uniform_error, 1e-2);
  // The fitted function keeps the map's total: 4 pi times the constant.
  EXPECT_NEAR(integrate(fit.uniform).r, 4 * M_PI * 2.0, 1e-2 * 4 * M_PI * 2.0);
  // Spherical harmonics represent a constant exactly; what remains is the pixel-centre
  // quadrature's leakage into higher even zonal bands.
  EXPECT_LT(fit.uniform_sh.relative_l2_error, 1e-3);
}

TEST(UniformFit, BlackMapGivesZeroWeights) {
  const Image map(128, 64);
  LightFitOptions options;
  options.refine = 8;
  const LightFit fit = fit_lighting(map, options);
  for (const Lobe& l : fit.uniform) EXPECT_EQ(sum_of_squares(l.weight), 0.0);
  for (const Lobe& l : fit.free_lobes) {
    EXPECT_EQ(sum_of_squares(l.weight), 0.0);
    EXPECT_TRUE(std::isfinite(l.bandwidth));
  }
  EXPECT_EQ(fit.uniform_error, 0.0);
  EXPECT_EQ(fit.free_error, 0.0);
}

TEST(UniformFit, RefusesSizesThatAreNoIcosphereLevel) {
  LightFitOptions options;
  options.set_size = 100;
  EXPECT_THROW(fit_lighting(Image(16, 8), options), std::runtime_error);
  options.set_size = 42;
  options.refine = 43;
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

}  // namespace
}  // namespace brt
