#include "compressor/light/light_quality.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "compressor/light/lobe_weights.h"
#include "core/math/constants.h"
#include "core/sphere/fibonacci.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

constexpr int kNormals = 512;

double squared(Rgb c) { return c.r * c.r + c.g * c.g + c.b * c.b; }

double relative_l2(const std::vector<Rgb>& reference, const std::vector<Rgb>& approximation) {
  double difference = 0, norm = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    difference += squared(approximation[i] - reference[i]);
    norm += squared(reference[i]);
  }
  return norm > 0 ? std::sqrt(difference / norm) : (difference > 0 ? INFINITY : 0.0);
}

// 2 pi * integral of kernel(t) P_l(t) over [a, b] for l = 0..order (Funk-Hecke), by
// 8-point Gauss-Legendre on 256 panels: exact to rounding for these smooth kernels.
template <class Kernel>
std::vector<double> zonal_coefficients(int order, double a, double b, Kernel kernel) {
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  std::vector<double> out(order + 1, 0.0), p(order + 1);
  const int panels = 256;
  const double half = 0.5 * (b - a) / panels;
  for (int panel = 0; panel < panels; ++panel) {
    const double mid = a + (2 * panel + 1) * half;
    for (int i = 0; i < 8; ++i) {
      const double t = mid + (i < 4 ? -1 : 1) * half * x[i % 4], weight = half * w[i % 4] * kernel(t);
      p[0] = 1;
      if (order > 0) p[1] = t;
      for (int l = 2; l <= order; ++l) p[l] = ((2 * l - 1) * t * p[l - 1] - (l - 1) * p[l - 2]) / l;
      for (int l = 0; l <= order; ++l) out[l] += kTwoPi * weight * p[l];
    }
  }
  return out;
}

// The clamped-cosine integral of every lobe at every normal, tabulated over the angle for
// bandwidths that many lobes share (a uniform set), evaluated directly otherwise.
std::vector<Rgb> lobe_irradiance(const LobeSet& lobes, const std::vector<Vec3>& normals) {
  std::map<double, int> shared;
  for (const Lobe& l : lobes) ++shared[l.bandwidth];
  constexpr int kTable = 2048;
  std::map<double, std::vector<double>> tables;
  for (const auto& [bandwidth, count] : shared) {
    if (count < 8) continue;
    std::vector<double>& t = tables[bandwidth];
    t.resize(kTable + 1);
    for (int i = 0; i <= kTable; ++i)
      t[i] = gaussian_srbf_clamped_cosine_integral(std::cos(kPi * i / kTable), bandwidth);
  }
  std::vector<Rgb> out(normals.size());
#pragma omp parallel for schedule(static) if (worth_parallel(normals.size() * lobes.size()))
  for (std::size_t n = 0; n < normals.size(); ++n) {
    Rgb sum;
    for (const Lobe& l : lobes) {
      const auto table = tables.find(l.bandwidth);
      double value;
      if (table == tables.end()) {
        value = gaussian_srbf_clamped_cosine_integral(dot(normals[n], l.centre), l.bandwidth);
      } else {
        const double u = angle_between(normals[n], l.centre) / kPi * kTable;
        const int i = std::min(kTable - 1, static_cast<int>(u));
        value = table->second[i] + (u - i) * (table->second[i + 1] - table->second[i]);
      }
      sum += value * l.weight;
    }
    out[n] = sum;
  }
  return out;
}

}  // namespace

LightingReference::LightingReference(const Image& map)
    : map_(map), energy_(latlong_energy(map)), normals_(fibonacci_sphere(kNormals)) {
  const LatLongGrid grid{map.width, map.height};
  std::vector<Vec3> directions = grid.directions();
  std::vector<Rgb> weighted(directions.size());
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) weighted[std::size_t(y) * map.width + x] = grid.solid_angle(y) * map.at(x, y);
  irradiance_.resize(kNormals);
  glossy_.resize(kNormals);
  const double glossy_cos = 1 + std::log(1e-16) / kGlossyBandwidth;  // beyond it the lobe is < 1e-16
  Progress progress("convolving the map for the fit report", kNormals);
#pragma omp parallel for schedule(dynamic, 4)
  for (int n = 0; n < kNormals; ++n) {
    Rgb e, g;
    for (std::size_t p = 0; p < directions.size(); ++p) {
      const double c = dot(normals_[n], directions[p]);
      if (c <= 0) continue;
      e += c * weighted[p];
      if (c > glossy_cos) g += std::exp(kGlossyBandwidth * (c - 1)) * weighted[p];
    }
    irradiance_[n] = e;
    glossy_[n] = g;
    progress.advance();
  }
}

LightingQuality LightingReference::compare(const Image& fit, Rgb energy, const std::vector<Rgb>& irradiance,
                                           const std::vector<Rgb>& glossy) const {
  LightingQuality q;
  q.l2 = latlong_relative_l2_error(map_, fit);
  const double reference = luminance(energy_);
  q.energy_ratio = reference > 0 ? luminance(energy) / reference : (luminance(energy) > 0 ? INFINITY : 1.0);
  q.irradiance_error = relative_l2(irradiance_, irradiance);
  q.glossy_error = relative_l2(glossy_, glossy);
  return q;
}

LightingQuality LightingReference::of_lobes(const LobeSet& lobes) const {
  std::vector<Rgb> glossy(normals_.size());
  for (std::size_t n = 0; n < normals_.size(); ++n)
    for (const Lobe& l : lobes)
      glossy[n] += gaussian_srbf_product_integral(normals_[n], kGlossyBandwidth, l.centre, l.bandwidth) * l.weight;
  return compare(render_latlong_average(lobes, map_.width, map_.height), integrate(lobes),
                 lobe_irradiance(lobes, normals_), glossy);
}

LightingQuality LightingReference::of_sh(const ShCoefficients& sh) const {
  const std::vector<double> cosine = zonal_coefficients(sh.order, 0, 1, [](double t) { return t; });
  const std::vector<double> lobe =
      zonal_coefficients(sh.order, -1, 1, [](double t) { return std::exp(kGlossyBandwidth * (t - 1)); });
  std::vector<Rgb> irradiance(normals_.size()), glossy(normals_.size());
  for (std::size_t n = 0; n < normals_.size(); ++n) {
    const std::vector<double> y = sh_evaluate(sh.order, normals_[n]);
    for (int l = 0; l <= sh.order; ++l)
      for (int m = -l; m <= l; ++m) {
        const Rgb c = y[sh_index(l, m)] * sh.c[sh_index(l, m)];
        irradiance[n] += cosine[l] * c;
        glossy[n] += lobe[l] * c;
      }
  }
  // The constant band alone carries the energy: integral of Y_0^0 = sqrt(4 pi).
  return compare(sh_render_latlong(sh, map_.width, map_.height), std::sqrt(kFourPi) * sh.c[0], irradiance, glossy);
}

}  // namespace brt
