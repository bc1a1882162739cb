#include "core/sh/spherical_harmonics.h"

#include <cmath>
#include <cstdlib>

#include "core/sphere/latlong.h"
#include "core/util/error.h"

namespace brt {
namespace {

inline int legendre_index(int l, int m) { return l * (l + 1) / 2 + m; }

void check_order(int order) {
  if (order < 0 || order > kMaxShOrder)
    throw Error("spherical harmonics order " + std::to_string(order) + ": expected 0.." + std::to_string(kMaxShOrder));
}

// cos(m phi_x) and sin(m phi_x) for every column x and m <= order: [m * width + x].
void azimuth_tables(int order, const LatLongGrid& grid, std::vector<double>& cos_table,
                    std::vector<double>& sin_table) {
  cos_table.resize(static_cast<std::size_t>(order + 1) * grid.width);
  sin_table.resize(cos_table.size());
  for (int m = 0; m <= order; ++m)
    for (int x = 0; x < grid.width; ++x) {
      cos_table[m * grid.width + x] = std::cos(m * grid.phi(x));
      sin_table[m * grid.width + x] = std::sin(m * grid.phi(x));
    }
}

}  // namespace

int sh_order_for_count(int count) {
  int best = 0;
  for (int l = 1; l <= kMaxShOrder; ++l)
    if (std::abs(sh_count(l) - count) < std::abs(sh_count(best) - count)) best = l;
  return best;
}

void sh_legendre(int order, double cos_theta, double sin_theta, std::vector<double>& out) {
  check_order(order);
  out.assign(static_cast<std::size_t>(legendre_index(order, order)) + 1, 0.0);
  double diagonal = 1.0 / std::sqrt(4.0 * M_PI);  // N_0^0 P_0^0
  for (int m = 0; m <= order; ++m) {
    if (m > 0) diagonal *= std::sqrt((2.0 * m + 1.0) / (2.0 * m)) * sin_theta;
    out[legendre_index(m, m)] = diagonal;
    if (m + 1 > order) break;
    out[legendre_index(m + 1, m)] = std::sqrt(2.0 * m + 3.0) * cos_theta * diagonal;
    for (int l = m + 2; l <= order; ++l) {
      const double a = std::sqrt((4.0 * l * l - 1.0) / (double(l) * l - double(m) * m));
      const double b = std::sqrt((double(l - 1) * (l - 1) - double(m) * m) / (4.0 * (l - 1) * (l - 1) - 1.0));
      out[legendre_index(l, m)] = a * (cos_theta * out[legendre_index(l - 1, m)] - b * out[legendre_index(l - 2, m)]);
    }
  }
}

std::vector<double> sh_evaluate(int order, Vec3 w) {
  std::vector<double> legendre;
  const double sin_theta = std::sqrt(std::max(0.0, w.x * w.x + w.z * w.z));
  sh_legendre(order, w.y, sin_theta, legendre);
  const double phi = std::atan2(w.z, w.x);
  std::vector<double> out(sh_count(order));
  for (int l = 0; l <= order; ++l) {
    out[sh_index(l, 0)] = legendre[legendre_index(l, 0)];
    for (int m = 1; m <= l; ++m) {
      const double p = M_SQRT2 * legendre[legendre_index(l, m)];
      out[sh_index(l, m)] = p * std::cos(m * phi);
      out[sh_index(l, -m)] = p * std::sin(m * phi);
    }
  }
  return out;
}

ShCoefficients sh_project_latlong(const Image& map, int order) {
  check_order(order);
  const LatLongGrid grid{map.width, map.height};
  std::vector<double> cos_table, sin_table, legendre;
  azimuth_tables(order, grid, cos_table, sin_table);
  ShCoefficients sh{order, std::vector<Rgb>(sh_count(order))};
  std::vector<Rgb> cos_sums(order + 1), sin_sums(order + 1);
  // Separable quadrature: per row, Fourier sums over the columns, then the Legendre
  // functions of that row's polar angle.
  for (int y = 0; y < grid.height; ++y) {
    for (int m = 0; m <= order; ++m) {
      Rgb c, s;
      for (int x = 0; x < grid.width; ++x) {
        const Rgb f = map.at(x, y);
        c += cos_table[m * grid.width + x] * f;
        s += sin_table[m * grid.width + x] * f;
      }
      cos_sums[m] = c;
      sin_sums[m] = s;
    }
    const double theta = grid.theta(y), weight = grid.solid_angle(y);
    sh_legendre(order, std::cos(theta), std::sin(theta), legendre);
    for (int l = 0; l <= order; ++l) {
      sh.c[sh_index(l, 0)] += (weight * legendre[legendre_index(l, 0)]) * cos_sums[0];
      for (int m = 1; m <= l; ++m) {
        const double p = weight * M_SQRT2 * legendre[legendre_index(l, m)];
        sh.c[sh_index(l, m)] += p * cos_sums[m];
        sh.c[sh_index(l, -m)] += p * sin_sums[m];
      }
    }
  }
  return sh;
}

Image sh_render_latlong(const ShCoefficients& sh, int width, int height) {
  check_order(sh.order);
  const int order = sh.order;
  const LatLongGrid grid{width, height};
  std::vector<double> cos_table, sin_table;
  azimuth_tables(order, grid, cos_table, sin_table);
  Image image(width, height);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    std::vector<double> legendre;
    const double theta = grid.theta(y);
    sh_legendre(order, std::cos(theta), std::sin(theta), legendre);
    std::vector<Rgb> cos_amp(order + 1), sin_amp(order + 1);
    for (int m = 0; m <= order; ++m)
      for (int l = m; l <= order; ++l) {
        const double p = (m == 0 ? 1.0 : M_SQRT2) * legendre[legendre_index(l, m)];
        cos_amp[m] += p * sh.c[sh_index(l, m)];
        if (m > 0) sin_amp[m] += p * sh.c[sh_index(l, -m)];
      }
    for (int x = 0; x < width; ++x) {
      Rgb f;
      for (int m = 0; m <= order; ++m)
        f += cos_table[m * width + x] * cos_amp[m] + sin_table[m * width + x] * sin_amp[m];
      image.set(x, y, f);
    }
  }
  return image;
}

}  // namespace brt
