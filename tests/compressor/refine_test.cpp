// Free-form refinement with Ceres: known free lobes, and determinism (the sun is in
// light_fit_test.cpp).
#include "compressor/light/refine.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "compressor/light/light_fit.h"
#include "compressor/light/lobe_weights.h"
#include "core/sphere/latlong.h"

namespace brt {
namespace {

TEST(Refine, RecoversKnownFreeLobes) {
  // Three lobes of very different bandwidths with comparable energy (weight / bandwidth).
  const LobeSet truth = {{normalized({1, 0.2, 0}), 20, {1, 1, 1}},
                         {normalized({-0.5, 0.5, 0.7}), 500, {25, 20, 15}},
                         {normalized({0.1, -0.9, -0.4}), 5000, {250, 300, 350}}};
  const Image map = render_latlong_average(truth, 1024, 512);
  const LobeSet uniform = fit_lobe_weights(map, uniform_lobes(2));
  RefineOptions options;
  const LobeSet free = refine_lobes(map, brightest_lobes(uniform, 3), uniform, options);
  const double error = latlong_relative_l2_error(map, render_latlong_average(free, 1024, 512));
  EXPECT_LT(error, 1e-3);
  EXPECT_LT(error, 0.1 * latlong_relative_l2_error(map, render_latlong(uniform, 1024, 512)));
}

TEST(Refine, SameLobesAtAnyThreadCount) {
  const LobeSet truth = {{normalized({1, 1, 0}), 80, {4, 2, 1}}, {{0, 1, 0}, 4, {1, 1, 1}}};
  const Image map = render_latlong(truth, 256, 128);
  omp_set_num_threads(1);
  const LobeSet uniform = fit_lobe_weights(map, uniform_lobes(2));
  const RefineOptions options;
  const LobeSet one = refine_lobes(map, brightest_lobes(uniform, 4), uniform, options);
  omp_set_num_threads(2);
  const LobeSet two = refine_lobes(map, brightest_lobes(uniform, 4), uniform, options);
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
