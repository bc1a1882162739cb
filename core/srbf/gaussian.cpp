#include "core/srbf/gaussian.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "core/math/constants.h"

namespace brt {
namespace {

// (1 - e^{-2x}) / x for x >= 0, with the limit 2 at x = 0. expm1 keeps full precision for
// tiny x, where the naive form would lose every digit.
double one_minus_exp_neg2x_over_x(double x) {
  if (x < 1e-300) return 2.0;
  return -std::expm1(-2.0 * x) / x;
}

// The integral over phi in [0, 2 pi] of max(0, a + b cos phi), b >= 0.
double clamped_ring(double a, double b) {
  if (b <= std::abs(a)) return a > 0 ? kTwoPi * a : 0.0;
  const double phi0 = std::acos(-a / b);  // where a + b cos phi crosses 0
  return 2 * (a * phi0 + std::sqrt(std::max(0.0, b * b - a * a)));
}

// Eight-point Gauss-Legendre rule on [-1, 1] (nodes +-x, weights w).
constexpr double kGaussX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr double kGaussW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

}  // namespace

double gaussian_srbf(Vec3 w, Vec3 centre, double bandwidth) {
  return std::exp(-0.5 * bandwidth * length_squared(w - centre));
}

double gaussian_srbf_integral(double bandwidth) { return kTwoPi * one_minus_exp_neg2x_over_x(bandwidth); }

double gaussian_srbf_product_integral(Vec3 centre1, double bandwidth1, Vec3 centre2, double bandwidth2) {
  // The two lobes in one order whichever order they come in: with fused multiply-adds
  // l1 xi1 + l2 xi2 rounds differently from l2 xi2 + l1 xi1, and the integral is symmetric
  // to the last bit only if it is computed the same way both times.
  if (std::tie(bandwidth2, centre2.x, centre2.y, centre2.z) < std::tie(bandwidth1, centre1.x, centre1.y, centre1.z)) {
    std::swap(centre1, centre2);
    std::swap(bandwidth1, bandwidth2);
  }
  const double sum = bandwidth1 + bandwidth2;
  const double r = length(bandwidth1 * centre1 + bandwidth2 * centre2);
  // r - (l1 + l2) cancels catastrophically when the centres nearly coincide. Since
  // r^2 - (l1 + l2)^2 = -l1 l2 |xi1 - xi2|^2, the difference is computed directly.
  const double exponent = -bandwidth1 * bandwidth2 * length_squared(centre1 - centre2) / (r + sum);
  // 2 pi e^{-(l1+l2)} (e^r - e^{-r}) / r = 2 pi e^{r - l1 - l2} (1 - e^{-2r}) / r.
  return kTwoPi * std::exp(exponent) * one_minus_exp_neg2x_over_x(r);
}

double gaussian_srbf_clamped_cosine_integral(double cos_angle, double bandwidth) {
  const double c = std::clamp(cos_angle, -1.0, 1.0), sn = std::sqrt(std::max(0.0, 1 - c * c));
  // In s = lambda (1 - t), t = w.xi, the weight is e^{-s} (below 4e-18 beyond s = 40). The
  // ring radius grows like sqrt(s) from the centre, so the integral runs over v = sqrt(s),
  // where the integrand 2 v e^{-v^2} ring(t) is smooth; it is split where the ring starts
  // and stops being clamped (t = +-sin of the angle), the integrand's kinks.
  const double v_max = std::sqrt(std::min(2 * bandwidth, 40.0));
  double breaks[4] = {0, std::sqrt(bandwidth * (1 - sn)), std::sqrt(bandwidth * (1 + sn)), v_max};
  std::sort(breaks + 1, breaks + 3);
  const double panel = std::min(0.25, v_max / 16);
  double sum = 0;
  for (int segment = 0; segment < 3; ++segment) {
    const double a = std::min(breaks[segment], v_max), b = std::min(breaks[segment + 1], v_max);
    if (b <= a) continue;
    const int panels = std::min(400, static_cast<int>(std::ceil((b - a) / panel)));
    const double half = 0.5 * (b - a) / panels;
    for (int p = 0; p < panels; ++p) {
      const double mid = a + (2 * p + 1) * half;
      for (int i = 0; i < 4; ++i)
        for (const double sign : {-1.0, 1.0}) {
          const double v = mid + sign * half * kGaussX[i], s = v * v;
          const double u = s / bandwidth, t = 1 - u;  // 1 - t^2 = u (2 - u) without cancellation
          const double ring = clamped_ring(t * c, std::sqrt(std::max(0.0, u * (2 - u))) * sn);
          sum += half * kGaussW[i] * 2 * v * std::exp(-s) * ring;
        }
    }
  }
  return sum / bandwidth;
}

double gaussian_srbf_support_angle(double bandwidth, double threshold) {
  // exp(lambda (cos a - 1)) = threshold  <=>  1 - cos a = -ln(threshold) / lambda.
  const double one_minus_cos = -std::log(threshold) / bandwidth;
  if (one_minus_cos >= 2.0) return kPi;
  // 1 - cos a = 2 sin^2(a / 2): accurate for the tiny angles of sharp lobes.
  return 2.0 * std::asin(std::sqrt(0.5 * one_minus_cos));
}

}  // namespace brt
