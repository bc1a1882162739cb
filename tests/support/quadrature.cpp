#include "tests/support/quadrature.h"

#include <cmath>

namespace brt::test {

QuadratureRule gauss_legendre(int n) {
  QuadratureRule rule;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), derivative = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    rule.nodes.push_back(x);
    rule.weights.push_back(2 / ((1 - x * x) * derivative * derivative));
  }
  return rule;
}

double integrate_cap(const std::function<double(Vec3)>& f, Vec3 pole, double theta_max, int panels, int phi_steps) {
  const Vec3 helper = std::abs(pole.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 t = normalized(cross(helper, pole)), b = cross(pole, t);
  static const QuadratureRule rule = gauss_legendre(16);
  const double panel_width = theta_max / panels;
  double total = 0;
  for (int p = 0; p < panels; ++p) {
    for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
      const double theta = panel_width * (p + 0.5 * (rule.nodes[i] + 1));
      const double st = std::sin(theta), ct = std::cos(theta);
      double ring = 0;
      for (int k = 0; k < phi_steps; ++k) {
        const double phi = 2 * M_PI * k / phi_steps;
        ring += f(st * std::cos(phi) * t + st * std::sin(phi) * b + ct * pole);
      }
      total += 0.5 * panel_width * rule.weights[i] * st * ring * (2 * M_PI / phi_steps);
    }
  }
  return total;
}

}  // namespace brt::test
