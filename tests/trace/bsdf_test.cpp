// BSDF models: sampling agrees with evaluation (two independent estimates of the
// directional albedo), densities integrate to at most one, no model reflects more than it
// receives, and all stay finite at grazing angles and extreme roughness.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math/constants.h"
#include "core/trace/bsdf.h"
#include "core/trace/sampler.h"

namespace brt {
namespace {

Vec3 direction_at(double theta) { return {std::sin(theta), 0, std::cos(theta)}; }

// Midpoint rule over the hemisphere in (cos theta, phi): integral of f(w) dw.
template <class F>
double hemisphere_integral(F f, int n = 400) {
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double z = (i + 0.5) / n, phi = 2 * kPi * (j + 0.5) / (2 * n), r = std::sqrt(1 - z * z);
      sum += f(Vec3{r * std::cos(phi), r * std::sin(phi), z});
    }
  return sum * (1.0 / n) * (2 * kPi / (2 * n));
}

std::vector<Bsdf> models() {
  Bsdf lambert;
  lambert.albedo = {1, 1, 1};
  Bsdf rough_metal{Bsdf::Type::conductor, {}, {1, 1, 1}, 0.5, 1.5};
  Bsdf shiny_metal{Bsdf::Type::conductor, {}, {1, 1, 1}, 0.15, 1.5};
  Bsdf plastic{Bsdf::Type::coated, {1, 1, 1}, {}, 0.3, 1.5};
  return {lambert, rough_metal, shiny_metal, plastic};
}

TEST(Bsdf, SamplingAgreesWithEvaluationAndConservesEnergy) {
  int index = 0;
  for (const Bsdf& b : models()) {
    for (double theta : {0.0, 0.7, 1.3}) {
      const Vec3 wo = direction_at(theta);
      const double quadrature = hemisphere_integral([&](Vec3 wi) { return bsdf_eval(b, wo, wi).g; });
      const double pdf_total = hemisphere_integral([&](Vec3 wi) { return bsdf_pdf(b, wo, wi); });
      double sampled = 0;
      const int n = 200000;
      for (int s = 0; s < n; ++s) {
        Sampler rng(7, static_cast<std::uint64_t>(index), static_cast<std::uint64_t>(s));
        const double u[3] = {rng.next(), rng.next(), rng.next()};
        const BsdfSample bs = bsdf_sample(b, wo, u);
        if (bs.valid) sampled += bs.weight.g;
      }
      sampled /= n;
      EXPECT_NEAR(sampled, quadrature, 0.01) << "model " << index << " theta " << theta;
      EXPECT_LE(quadrature, 1.0 + 1e-3) << "model " << index << " theta " << theta;
      EXPECT_LE(pdf_total, 1.0 + 1e-3) << "model " << index << " theta " << theta;
      EXPECT_GT(pdf_total, 0.7) << "model " << index << " theta " << theta;
    }
    ++index;
  }
}

TEST(Bsdf, LambertIsAlbedoOverPi) {
  Bsdf b;
  b.albedo = {0.5, 0.25, 1};
  const Rgb f = bsdf_eval(b, direction_at(0.3), direction_at(-0.6));
  EXPECT_DOUBLE_EQ(f.r, 0.5 * std::cos(0.6) / kPi);
  EXPECT_DOUBLE_EQ(f.b, std::cos(0.6) / kPi);
}

TEST(Bsdf, FiniteAtGrazingAnglesAndExtremeRoughness) {
  for (double roughness : {1e-6, 1e-3, 1.0}) {
    for (Bsdf::Type type : {Bsdf::Type::conductor, Bsdf::Type::coated}) {
      Bsdf b{type, {1, 1, 1}, {1, 1, 1}, roughness, 1.5};
      for (double theta : {0.0, kPi / 2 - 1e-6, kPi / 2 - 1e-9, kPi / 2}) {
        const Vec3 wo = direction_at(theta);
        for (int s = 0; s < 1000; ++s) {
          Sampler rng(3, 0, static_cast<std::uint64_t>(s));
          const double u[3] = {rng.next(), rng.next(), rng.next()};
          const BsdfSample bs = bsdf_sample(b, wo, u);
          ASSERT_TRUE(std::isfinite(bs.weight.r) && std::isfinite(bs.pdf)) << roughness << " " << theta;
          if (bs.valid) {
            ASSERT_LE(bs.weight.g, 1.0 + 1e-6) << "a white microfacet model never amplifies";
          }
        }
        const Rgb f = bsdf_eval(b, wo, direction_at(-theta));
        ASSERT_TRUE(std::isfinite(f.r));
      }
    }
  }
}

TEST(Bsdf, DielectricFresnelLimits) {
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.5), 0.04, 1e-12);  // ((n-1)/(n+1))^2
  EXPECT_NEAR(fresnel_dielectric(0.0, 1.5), 1.0, 1e-12);
  EXPECT_NEAR(fresnel_dielectric(0.5, 1.0), 0.0, 1e-12);
}

}  // namespace
}  // namespace brt
