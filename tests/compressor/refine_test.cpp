// Free-form refinement with Ceres: a 1e5 sun of bandwidth 5e4, known free lobes, and
// determinism.
#include "compressor/light/refine.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "compressor/light/light_fit.h"
#include "compressor/light/lobe_weights.h"
#include "core/sphere/latlong.h"

namespace brt {
namespace {

// A dim sky (0.5 above, 0.1 below the horizon) with a sun lobe of bandwidth 5e4 peaking
// at 1e5.
Image sun_map(Vec3 sun) {
  const LobeSet lobe = {{sun, 5e4, {1e5, 1e5, 1e5}}};
  Image map = render_latlong(lobe, 1024, 512);
  const LatLongGrid grid{map.width, map.height};
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const double sky = grid.direction(x, y).y > 0 ? 0.5 : 0.1;
      map.set(x, y, map.at(x, y) + Rgb{sky, sky, sky});
    }
  return map;
}

TEST(Refine, SunOfBandwidth5e4AndRadiance1e5) {
  const Vec3 sun = normalized({0.3, 0.6, -0.5});
  const Image map = sun_map(sun);
  LightFitOptions options;
  options.refine = 16;
  const LightFit fit = fit_lighting(map, options);
  for (const LobeSet* set : {&fit.uniform, &fit.free_lobes})
    for (const Lobe& l : *set) {
      ASSERT_TRUE(std::isfinite(l.weight.r) && std::isfinite(l.bandwidth));
      ASSERT_GE(l.weight.r, 0);
    }
  EXPECT_TRUE(std::isfinite(fit.uniform_error));
  // Neither 642 uniform lobes of bandwidth ~60 nor 625 spherical harmonics can localise a
  // sun of bandwidth 5e4: both leave nearly all of its energy. Free lobes can, and at equal
  // coefficient count beat spherical harmonics by far.
  EXPECT_GT(fit.uniform_error, 0.9);
  EXPECT_GT(fit.uniform_sh.relative_l2_error, 0.9);
  EXPECT_LT(fit.free_error, fit.free_sh.relative_l2_error);
  EXPECT_LT(fit.free_error, 0.05);
  EXPECT_GT(fit.free_sh.relative_l2_error, 0.9);
  // One refined lobe became the sun.
  const Lobe brightest = brightest_lobes(fit.free_lobes, 1).front();
  EXPECT_LT(angle_between(brightest.centre, sun), 1e-3);
  EXPECT_NEAR(std::log(brightest.bandwidth), std::log(5e4), std::log(1.5));
}

TEST(Refine, RecoversKnownFreeLobes) {
  // Three lobes of very different bandwidths with comparable energy (weight / bandwidth).
  const LobeSet truth = {{normalized({1, 0.2, 0}), 20, {1, 1, 1}},
                         {normalized({-0.5, 0.5, 0.7}), 500, {25, 20, 15}},
                         {normalized({0.1, -0.9, -0.4}), 5000, {250, 300, 350}}};
  const Image map = render_latlong(truth, 1024, 512);
  LightFitOptions options;
  options.set_size = 162;
  options.refine = 3;
  const LightFit fit = fit_lighting(map, options);
  EXPECT_LT(fit.free_error, 1e-3);
  EXPECT_LT(fit.free_error, 0.1 * fit.uniform_error);
}

TEST(Refine, SameLobesAtAnyThreadCount) {
  const LobeSet truth = {{normalized({1, 1, 0}), 80, {4, 2, 1}}, {{0, 1, 0}, 4, {1, 1, 1}}};
  const Image map = render_latlong(truth, 256, 128);
  omp_set_num_threads(1);
  const LobeSet uniform = fit_lobe_weights(map, uniform_lobes(2));
  RefineOptions options;
  options.lobes = 4;
  const LobeSet one = refine_lobes(map, uniform, options);
  omp_set_num_threads(2);
  const LobeSet two = refine_lobes(map, uniform, options);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].centre.x, two[k].centre.x);
    EXPECT_EQ(one[k].bandwidth, two[k].bandwidth);
    EXPECT_EQ(one[k].weight.g, two[k].weight.g);
  }
}

}  // namespace
}  // namespace brt
