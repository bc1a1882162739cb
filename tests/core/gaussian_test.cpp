// Closed forms of the Gaussian SRBF against independent quadrature, over the whole
// documented bandwidth range [1e-6, 1e6].
#include "core/srbf/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/math/rotation.h"
#include "core/srbf/lobe_set.h"
#include "tests/support/quadrature.h"

namespace brt {
namespace {

const std::vector<double> kBandwidths = {1e-6, 1e-4, 1e-2, 0.5, 1, 7, 30, 100, 1e3, 1e4, 5e4, 1e5, 1e6};
const std::vector<double> kSeparations = {0, 1e-5, 1e-3, 0.05, 0.5, M_PI / 2, 3.0, M_PI};

// Half-angle of the cap outside which exp(-r (1 - cos theta)) < 1e-20.
double cap_angle(double r) {
  const double one_minus_cos = 46.0 / r;
  return one_minus_cos >= 2 ? M_PI : std::acos(1 - one_minus_cos);
}

Vec3 direction_at_angle(Vec3 from, double angle) {
  return Rotation::axis_angle(normalized(cross(from, {0.3, 0.2, 0.9})), angle).apply(from);
}

TEST(GaussianSrbf, PeakIsOneAndValueMatchesDefinition) {
  const Vec3 xi = normalized({1, 2, 3});
  for (double lambda : kBandwidths) {
    EXPECT_EQ(gaussian_srbf(xi, xi, lambda), 1.0);
    const Vec3 w = direction_at_angle(xi, 0.3);
    EXPECT_NEAR(gaussian_srbf(w, xi, lambda), std::exp(lambda * (dot(w, xi) - 1)),
                1e-12 * std::exp(lambda * (dot(w, xi) - 1)) + 1e-300);
  }
}

TEST(GaussianSrbf, IntegralMatchesQuadrature) {
  const Vec3 xi = normalized({-0.2, 0.7, 0.4});
  for (double lambda : kBandwidths) {
    const double quadrature =
        test::integrate_cap([&](Vec3 w) { return gaussian_srbf(w, xi, lambda); }, xi, cap_angle(lambda));
    const double closed = gaussian_srbf_integral(lambda);
    EXPECT_TRUE(std::isfinite(closed));
    EXPECT_NEAR(closed, quadrature, 1e-10 * quadrature) << "lambda " << lambda;
  }
}

TEST(GaussianSrbf, IntegralLimits) {
  // Tiny bandwidth: nearly constant 1, integral 4 pi (1 - lambda + 2 lambda^2 / 3 - ...).
  EXPECT_NEAR(gaussian_srbf_integral(1e-6), 4 * M_PI * (1 - 1e-6 + 2e-12 / 3), 1e-14);
  EXPECT_NEAR(gaussian_srbf_integral(1e-300), 4 * M_PI, 1e-15);
  // Huge bandwidth: 2 pi / lambda.
  EXPECT_DOUBLE_EQ(gaussian_srbf_integral(1e6), 2 * M_PI / 1e6);
}

TEST(GaussianSrbf, ProductIntegralMatchesQuadrature) {
  const Vec3 a = normalized({0.1, 0.9, -0.3});
  for (double l1 : kBandwidths)
    for (double l2 : kBandwidths)
      for (double separation : kSeparations) {
        const Vec3 b = direction_at_angle(a, separation);
        const double closed = gaussian_srbf_product_integral(a, l1, b, l2);
        ASSERT_TRUE(std::isfinite(closed));
        ASSERT_GE(closed, 0);
        const Vec3 sum = l1 * a + l2 * b;
        const double r = length(sum);
        // The product peaks on the axis of l1 a + l2 b; integrate around it.
        const Vec3 pole = r > 1e-9 * (l1 + l2) ? normalized(sum) : a;
        const double quadrature =
            test::integrate_cap([&](Vec3 w) { return gaussian_srbf(w, a, l1) * gaussian_srbf(w, b, l2); }, pole,
                                r > 1e-9 * (l1 + l2) ? cap_angle(r) : M_PI);
        const double tolerance = 1e-9 * quadrature + 1e-280;
        EXPECT_NEAR(closed, quadrature, tolerance) << "l1 " << l1 << " l2 " << l2 << " separation " << separation;
      }
}

TEST(GaussianSrbf, ProductIntegralInAGenericFrame) {
  // For moderate bandwidths the whole sphere can be integrated around an unrelated pole,
  // so the check does not rely on the product being a single Gaussian.
  const Vec3 a = normalized({0.5, 0.5, 0.2}), b = normalized({-0.4, 0.6, 0.7});
  for (double l1 : {1e-6, 0.3, 2.0, 9.0})
    for (double l2 : {1e-3, 1.0, 5.0}) {
      const double quadrature = test::integrate_cap(
          [&](Vec3 w) { return gaussian_srbf(w, a, l1) * gaussian_srbf(w, b, l2); }, Vec3{0, 1, 0}, M_PI, 256, 256);
      EXPECT_NEAR(gaussian_srbf_product_integral(a, l1, b, l2), quadrature, 1e-9 * quadrature);
    }
}

TEST(GaussianSrbf, ProductIntegralIsSymmetricAndBounded) {
  const Vec3 a = normalized({0.3, -0.8, 0.1});
  for (double l1 : kBandwidths)
    for (double l2 : kBandwidths)
      for (double separation : kSeparations) {
        const Vec3 b = direction_at_angle(a, separation);
        const double ab = gaussian_srbf_product_integral(a, l1, b, l2);
        EXPECT_DOUBLE_EQ(ab, gaussian_srbf_product_integral(b, l2, a, l1));
        // Cauchy-Schwarz: <G1, G2> <= |G1| |G2|, where G^2 is a lobe of bandwidth 2 lambda.
        const double bound = std::sqrt(gaussian_srbf_integral(2 * l1) * gaussian_srbf_integral(2 * l2));
        EXPECT_LE(ab, bound * (1 + 1e-12));
      }
  // Equal lobes: the product integral is the integral of the lobe of double bandwidth.
  for (double l : kBandwidths)
    EXPECT_NEAR(gaussian_srbf_product_integral(a, l, a, l), gaussian_srbf_integral(2 * l),
                1e-14 * gaussian_srbf_integral(2 * l));
}

TEST(GaussianSrbf, RotationInvariance) {
  const Rotation rotation = Rotation::axis_angle({0.2, -1.0, 0.4}, 2.1);
  const Vec3 a = normalized({0.6, 0.1, -0.7});
  for (double l1 : kBandwidths)
    for (double separation : {0.0, 1e-3, 0.7, 2.5}) {
      const Vec3 b = direction_at_angle(a, separation);
      const double before = gaussian_srbf_product_integral(a, l1, b, 40.0);
      const double after = gaussian_srbf_product_integral(rotation.apply(a), l1, rotation.apply(b), 40.0);
      EXPECT_NEAR(after, before, 1e-9 * before + 1e-300);
    }
  const LobeSet lobes = {{a, 3.0, {1, 2, 3}}, {normalized({0, 1, 0}), 500.0, {0.5, 0, 1}}};
  const LobeSet turned = rotated(lobes, rotation);
  for (const Vec3 w : {a, normalized({0.1, 1, 0.05}), normalized({-1, -1, 1})}) {
    const Rgb original = evaluate(lobes, w), moved = evaluate(turned, rotation.apply(w));
    EXPECT_NEAR(moved.r, original.r, 1e-9);
    EXPECT_NEAR(moved.g, original.g, 1e-9);
    EXPECT_NEAR(moved.b, original.b, 1e-9);
  }
  EXPECT_NEAR(integrate(turned).g, integrate(lobes).g, 1e-12);
}

TEST(GaussianSrbf, SupportAngleIsWhereTheLobeMeetsTheThreshold) {
  const Vec3 xi{0, 1, 0};
  for (double lambda : {1e-3, 1.0, 100.0, 1e4, 1e6}) {
    const double angle = gaussian_srbf_support_angle(lambda, 1e-10);
    if (angle < M_PI) {
      EXPECT_NEAR(gaussian_srbf(direction_at_angle(xi, angle), xi, lambda), 1e-10, 1e-13);
    } else {
      EXPECT_GE(gaussian_srbf(Vec3{0, -1, 0}, xi, lambda), 1e-10);
    }
  }
}

TEST(GaussianSrbf, ClampedCosineIntegralMatchesQuadrature) {
  const Vec3 xi = normalized({0.3, 0.8, -0.2});
  for (double lambda : {1e-6, 0.5, 7.0, 100.0, 1e4, 1e6})
    for (double separation : {0.0, 0.5, M_PI / 2, 2.0, M_PI}) {
      const Vec3 n = direction_at_angle(xi, separation);
      const double closed = gaussian_srbf_clamped_cosine_integral(dot(n, xi), lambda);
      ASSERT_TRUE(std::isfinite(closed));
      const double quadrature =
          test::integrate_cap([&](Vec3 w) { return gaussian_srbf(w, xi, lambda) * std::max(0.0, dot(w, n)); }, xi,
                              cap_angle(lambda), 128, 1024);
      // The quadrature's trapezoid rule in phi meets the cosine's kink: ~1e-5 relative.
      EXPECT_NEAR(closed, quadrature, 1e-4 * quadrature + 1e-9 * gaussian_srbf_integral(lambda))
          << "lambda " << lambda << " separation " << separation;
    }
  // Limits: a flat lobe sees the cosine's integral pi; a sharp one 2 pi cos / lambda.
  EXPECT_NEAR(gaussian_srbf_clamped_cosine_integral(0.3, 1e-9), M_PI, 1e-6 * M_PI);
  EXPECT_NEAR(gaussian_srbf_clamped_cosine_integral(0.5, 1e6), 2 * M_PI * 0.5 / 1e6, 1e-5 * 2 * M_PI * 0.5 / 1e6);
  EXPECT_EQ(gaussian_srbf_clamped_cosine_integral(-0.5, 1e6), 0.0);
}

// Pixel averages: the energy of a lobe far narrower than a pixel stays whole wherever it
// sits; wide lobes are sampled at pixel centres as before.
TEST(LobeSet, PixelAveragesKeepTheEnergyOfNarrowLobes) {
  const int width = 256, height = 128;
  std::vector<double> solid_angle(height);
  for (int y = 0; y < height; ++y)
    solid_angle[y] = 2 * M_PI / width * (std::cos(M_PI * y / height) - std::cos(M_PI * (y + 1) / height));
  for (double lambda : {1e3, 1e4, 1e5, 1e6})
    for (Vec3 centre : {normalized({0.3, 0.5, 0.1}), normalized({1, 1e-3, 0}), normalized({0.01, 1, 0.02})}) {
      const Lobe lobe{centre, lambda, {1, 1, 1}};
      const Image average = render_latlong_average({lobe}, width, height);
      double energy = 0;
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) energy += solid_angle[y] * average.at(x, y).r;
      EXPECT_NEAR(energy, gaussian_srbf_integral(lambda), 5e-3 * gaussian_srbf_integral(lambda))
          << "lambda " << lambda << " centre y " << centre.y;
    }
  const LobeSet wide = {{normalized({1, 2, 3}), 20, {1, 2, 3}}};
  EXPECT_EQ(render_latlong_average(wide, width, height).rgb, render_latlong(wide, width, height).rgb);
}

}  // namespace
}  // namespace brt
