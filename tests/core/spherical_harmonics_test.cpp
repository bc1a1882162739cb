// Real spherical harmonics up to order 30: orthonormality, closed forms, the addition
// theorem as a stability check, and projection of lat-long maps.
#include "core/sh/spherical_harmonics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/sphere/latlong.h"
#include "tests/support/quadrature.h"

namespace brt {
namespace {

TEST(SphericalHarmonics, OrthonormalUpToOrder30) {
  const int order = kMaxShOrder, n = sh_count(order);
  // Gauss-Legendre in cos(theta) and 64 uniform azimuths integrate products of degree <= 60
  // exactly.
  const test::QuadratureRule rule = test::gauss_legendre(32);
  const int phi_steps = 64;
  std::vector<double> gram(static_cast<std::size_t>(n) * n, 0.0);
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
    const double ct = rule.nodes[i], st = std::sqrt(1 - ct * ct);
    for (int k = 0; k < phi_steps; ++k) {
      const double phi = 2 * M_PI * k / phi_steps;
      const std::vector<double> y = sh_evaluate(order, {st * std::cos(phi), ct, st * std::sin(phi)});
      const double w = rule.weights[i] * 2 * M_PI / phi_steps;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) gram[a * n + b] += w * y[a] * y[b];
    }
  }
  double worst = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b <= a; ++b) worst = std::max(worst, std::abs(gram[a * n + b] - (a == b ? 1.0 : 0.0)));
  EXPECT_LT(worst, 1e-12);
}

TEST(SphericalHarmonics, MatchClosedFormsOfLowOrders) {
  const Vec3 w = normalized({0.3, -0.5, 0.8});
  const std::vector<double> y = sh_evaluate(2, w);
  const double c0 = 0.5 / std::sqrt(M_PI), c1 = std::sqrt(3 / (4 * M_PI));
  EXPECT_NEAR(y[sh_index(0, 0)], c0, 1e-15);
  EXPECT_NEAR(y[sh_index(1, 0)], c1 * w.y, 1e-15);   // cos(theta) is the y component
  EXPECT_NEAR(y[sh_index(1, 1)], c1 * w.x, 1e-15);   // cos(phi) sin(theta)
  EXPECT_NEAR(y[sh_index(1, -1)], c1 * w.z, 1e-15);  // sin(phi) sin(theta)
  EXPECT_NEAR(y[sh_index(2, 0)], std::sqrt(5 / (16 * M_PI)) * (3 * w.y * w.y - 1), 1e-15);
  EXPECT_NEAR(y[sh_index(2, 1)], std::sqrt(15 / (4 * M_PI)) * w.x * w.y, 1e-15);
}

TEST(SphericalHarmonics, AdditionTheoremHoldsEverywhereIncludingThePoles) {
  // sum_m Y_lm(w)^2 = (2 l + 1) / (4 pi) for every l: a sensitive test of the recurrence.
  for (const double theta : {0.0, 1e-9, 1e-4, 0.3, 1.2, M_PI / 2, 2.9, M_PI - 1e-9, M_PI}) {
    const std::vector<double> y = sh_evaluate(kMaxShOrder, spherical_direction(theta, 0.7));
    for (int l = 0; l <= kMaxShOrder; ++l) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) {
        ASSERT_TRUE(std::isfinite(y[sh_index(l, m)]));
        sum += y[sh_index(l, m)] * y[sh_index(l, m)];
      }
      EXPECT_NEAR(sum, (2 * l + 1) / (4 * M_PI), 1e-12) << "l " << l << " theta " << theta;
    }
  }
}

TEST(SphericalHarmonics, ProjectionRecoversABandLimitedMap) {
  const int order = 6;
  ShCoefficients truth{order, std::vector<Rgb>(sh_count(order))};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Rgb& c : truth.c) c = {u(rng), u(rng), u(rng)};
  const Image map = sh_render_latlong(truth, 512, 256);
  const ShCoefficients projected = sh_project_latlong(map, order);
  for (int i = 0; i < sh_count(order); ++i) {
    EXPECT_NEAR(projected.c[i].r, truth.c[i].r, 2e-4);
    EXPECT_NEAR(projected.c[i].b, truth.c[i].b, 2e-4);
  }
  // And the map is reproduced.
  EXPECT_LT(latlong_relative_l2_error(map, sh_render_latlong(projected, 512, 256)), 1e-4);
}

TEST(SphericalHarmonics, OrderForCount) {
  EXPECT_EQ(sh_order_for_count(642), 24);  // 625 coefficients
  EXPECT_EQ(sh_order_for_count(64), 7);
  EXPECT_EQ(sh_order_for_count(1), 0);
  EXPECT_EQ(sh_order_for_count(100000), kMaxShOrder);
  EXPECT_THROW(sh_evaluate(31, {0, 1, 0}), std::runtime_error);
}

}  // namespace
}  // namespace brt
