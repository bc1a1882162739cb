// Environment importance sampling: the density integrates to one, matches where samples
// land, and agrees with the radiance it is built from.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math/constants.h"
#include "core/trace/sampler.h"
#include "renderer/render/environment_light.h"

namespace brt {
namespace {

Environment test_environment(double rotation) {
  auto map = std::make_shared<Image>(32, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) map->set(x, y, {0.1 + x * 0.01, 0.2, 0.1 * y});
  map->set(5, 3, {1e5, 1e5, 1e5});                          // HDR sun texel
  for (int x = 0; x < 32; ++x) map->set(x, 15, {0, 0, 0});  // a black row is never sampled
  Environment e;
  e.map = map;
  e.rotation_degrees = rotation;
  return e;
}

TEST(EnvironmentLight, DensityIntegratesToOneAndMatchesSamples) {
  for (double rotation : {0.0, 73.0}) {
    const EnvironmentLight light(test_environment(rotation));
    // The density is constant over each (rotated) texel: summing it at texel centres times
    // their solid angles integrates it exactly.
    const LatLongGrid grid{32, 16};
    const double c = std::cos(rotation * kPi / 180), s = std::sin(rotation * kPi / 180);
    double total = 0;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 32; ++x) {
        const Vec3 m = grid.direction(x, y);
        total += light.pdf({c * m.x + s * m.z, m.y, -s * m.x + c * m.z}) * grid.solid_angle(y);
      }
    EXPECT_NEAR(total, 1.0, 1e-9) << rotation;
    // Every sample's reported density is the density of its direction, and no sample
    // comes from the black row (theta > 15/16 pi, i.e. y < cos(15 pi / 16)).
    for (int s = 0; s < 20000; ++s) {
      Sampler rng(1, 2, static_cast<std::uint64_t>(s));
      double pdf, looked_up_pdf;
      Rgb radiance;
      const Vec3 w = light.sample(rng.next(), rng.next(), pdf, radiance);
      ASSERT_NEAR(length(w), 1.0, 1e-12);
      ASSERT_NEAR(pdf, light.pdf(w), 1e-9 * pdf) << s;
      const Rgb looked_up = light.evaluate(w, looked_up_pdf);
      ASSERT_EQ(radiance.g, looked_up.g) << s;
      ASSERT_EQ(looked_up_pdf, light.pdf(w)) << s;
      ASSERT_GT(w.y, std::cos(15 * kPi / 16) - 1e-9);
    }
  }
}

// Monte Carlo estimate of the irradiance-like integral of radiance over the sphere, with
// importance and uniform sampling, against the exact texel sum.
TEST(EnvironmentLight, ImportanceAndUniformEstimatesAgreeWithTheExactIntegral) {
  const Environment env = test_environment(20);
  const LatLongGrid grid{32, 16};
  double exact = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) exact += env.map->at(x, y).g * grid.solid_angle(y);
  for (bool importance : {true, false}) {
    const EnvironmentLight light(env, importance);
    double sum = 0;
    const int n = importance ? 20000 : 2000000;
    for (int s = 0; s < n; ++s) {
      Sampler rng(9, importance, static_cast<std::uint64_t>(s));
      double pdf;
      Rgb radiance;
      light.sample(rng.next(), rng.next(), pdf, radiance);
      sum += radiance.g / pdf;
    }
    EXPECT_NEAR(sum / n, exact, 0.02 * exact) << (importance ? "importance" : "uniform");
  }
}

TEST(EnvironmentLight, RotationTurnsTheMapAboutUp) {
  Environment env = test_environment(90);
  const EnvironmentLight turned(env);
  env.rotation_degrees = 0;
  const EnvironmentLight plain(env);
  // Rotating by +90 degrees about +Y takes +X to -Z.
  const Vec3 w = normalized(Vec3{0.6, 0.3, 0.2});
  const Vec3 turned_w{w.z, w.y, -w.x};
  EXPECT_EQ(turned.radiance(turned_w).r, plain.radiance(w).r);
}

}  // namespace
}  // namespace brt

namespace brt {
namespace {

// The alias table draws each bin with its probability (zero-weight bins never) and the
// offset within a bin is uniform.
TEST(Distribution1D, DrawsBinsWithTheirProbabilities) {
  const std::vector<double> weights = {0, 3, 1, 0, 0, 6, 1e-9, 2};
  const Distribution1D d(weights);
  std::vector<double> count(weights.size(), 0);
  double offset_sum = 0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i) {
    double offset;
    const std::size_t bin = d.sample((i + 0.5) / n, offset);
    ASSERT_GE(offset, 0.0);
    ASSERT_LT(offset, 1.0);
    count[bin] += 1;
    offset_sum += offset;
  }
  for (std::size_t b = 0; b < weights.size(); ++b) {
    EXPECT_NEAR(count[b] / n, weights[b] / 12.000000001, 1e-5) << b;
    EXPECT_DOUBLE_EQ(d.probability(b), weights[b] / 12.000000001);
  }
  EXPECT_EQ(count[0] + count[3] + count[4], 0);
  EXPECT_NEAR(offset_sum / n, 0.5, 1e-4);
  EXPECT_TRUE(Distribution1D(std::vector<double>{0, 0}).empty());
}

}  // namespace
}  // namespace brt
