#include "core/srbf/gaussian.h"

#include <cmath>

namespace brt {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// (1 - e^{-2x}) / x for x >= 0, with the limit 2 at x = 0. expm1 keeps full precision for
// tiny x, where the naive form would lose every digit.
double one_minus_exp_neg2x_over_x(double x) {
  if (x < 1e-300) return 2.0;
  return -std::expm1(-2.0 * x) / x;
}

}  // namespace

double gaussian_srbf(Vec3 w, Vec3 centre, double bandwidth) {
  return std::exp(-0.5 * bandwidth * length_squared(w - centre));
}

double gaussian_srbf_integral(double bandwidth) {
  return kTwoPi * one_minus_exp_neg2x_over_x(bandwidth);
}

double gaussian_srbf_product_integral(Vec3 centre1, double bandwidth1, Vec3 centre2,
                                      double bandwidth2) {
  const double sum = bandwidth1 + bandwidth2;
  const double r = length(bandwidth1 * centre1 + bandwidth2 * centre2);
  // r - (l1 + l2) cancels catastrophically when the centres nearly coincide. Since
  // r^2 - (l1 + l2)^2 = -l1 l2 |xi1 - xi2|^2, the difference is computed directly.
  const double exponent =
      -bandwidth1 * bandwidth2 * length_squared(centre1 - centre2) / (r + sum);
  // 2 pi e^{-(l1+l2)} (e^r - e^{-r}) / r = 2 pi e^{r - l1 - l2} (1 - e^{-2r}) / r.
  return kTwoPi * std::exp(exponent) * one_minus_exp_neg2x_over_x(r);
}

double gaussian_srbf_support_angle(double bandwidth, double threshold) {
  // exp(lambda (cos a - 1)) = threshold  <=>  1 - cos a = -ln(threshold) / lambda.
  const double one_minus_cos = -std::log(threshold) / bandwidth;
  if (one_minus_cos >= 2.0) return M_PI;
  // 1 - cos a = 2 sin^2(a / 2): accurate for the tiny angles of sharp lobes.
  return 2.0 * std::asin(std::sqrt(0.5 * one_minus_cos));
}

}  // namespace brt
