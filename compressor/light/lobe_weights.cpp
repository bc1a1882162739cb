#include "compressor/light/lobe_weights.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compressor/light/nnls.h"
#include "core/sphere/icosphere.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

double& channel_of(Rgb& c, int channel) { return channel == 0 ? c.r : channel == 1 ? c.g : c.b; }
double channel_of(const Rgb& c, int channel) { return channel == 0 ? c.r : channel == 1 ? c.g : c.b; }

// The projection of a lobe wide against a pixel: pixel-centre quadrature over its support.
Rgb project_wide(const Image& map, const LatLongGrid& grid, const std::vector<Vec3>& directions,
                 const std::vector<double>& solid_angle, const Lobe& lobe) {
  const LobeSupport support = lobe_support(lobe, map.height);
  Rgb sum;
  for (int y = support.first_row; y <= support.last_row; ++y) {
    Rgb row;
    for (int x = 0; x < grid.width; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * map.width + x;
      const double d2 = length_squared(directions[p] - lobe.centre);
      if (d2 > support.max_chord_squared) continue;
      row += std::exp(-0.5 * lobe.bandwidth * d2) * map.at(x, y);
    }
    sum += solid_angle[y] * row;
  }
  return sum;
}

}  // namespace

LobeSet uniform_lobes(int level) {
  LobeSet lobes;
  const double bandwidth = icosphere_bandwidth(level);
  for (const Vec3& centre : icosphere_directions(level)) lobes.push_back({centre, bandwidth, {}});
  return lobes;
}

Eigen::MatrixXd lobe_gram(const LobeSet& lobes, int width, int height) {
  const int n = static_cast<int>(lobes.size());
  Eigen::MatrixXd gram(n, n);
#pragma omp parallel for schedule(dynamic, 8) if (worth_parallel(std::size_t(n) * n))
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      gram(i, j) = gram(j, i) =
          gaussian_srbf_product_integral(lobes[i].centre, lobes[i].bandwidth, lobes[j].centre, lobes[j].bandwidth);
  // Narrow lobes: their pixel averages against every lobe's value on those pixels (its own
  // pixel average when it is narrow too, else its value at the pixel centre).
  const LatLongGrid grid{width, height};
  std::vector<int> narrow;
  std::vector<std::vector<LobePixel>> pixels(n);
  for (int i = 0; i < n; ++i)
    if (lobe_subsamples(lobes[i].bandwidth, height) > 1) {
      narrow.push_back(i);
      pixels[i] = lobe_pixel_averages(lobes[i], width, height);
    }
  auto value_at = [&](int j, const LobePixel& p) {
    if (pixels[j].empty()) return gaussian_srbf(grid.direction(p.x, p.y), lobes[j].centre, lobes[j].bandwidth);
    for (const LobePixel& q : pixels[j])
      if (q.x == p.x && q.y == p.y) return q.average;
    return 0.0;
  };
  for (const int i : narrow)
    for (int j = 0; j < n; ++j) {
      double sum = 0;
      for (const LobePixel& p : pixels[i]) sum += grid.solid_angle(p.y) * p.average * value_at(j, p);
      gram(i, j) = gram(j, i) = sum;
    }
  return gram;
}

Rgb latlong_energy(const Image& map) {
  const LatLongGrid grid{map.width, map.height};
  Rgb sum;
  for (int y = 0; y < map.height; ++y) {
    Rgb row;
    for (int x = 0; x < map.width; ++x) row += map.at(x, y);
    sum += grid.solid_angle(y) * row;
  }
  return sum;
}

std::vector<Rgb> project_onto_lobes(const Image& map, const LobeSet& lobes) {
  const LatLongGrid grid{map.width, map.height};
  std::vector<double> solid_angle(map.height);
  for (int y = 0; y < map.height; ++y) solid_angle[y] = grid.solid_angle(y);
  const std::vector<Vec3> directions = grid.directions();
  std::vector<Rgb> projections(lobes.size());
  Progress progress("projecting map onto " + std::to_string(lobes.size()) + " lobes", lobes.size());
  // One lobe per task with a fixed summation order inside: the same result at any thread count.
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 8) if (worth_parallel(lobes.size() * map.rgb.size() / 8))
  for (std::size_t k = 0; k < lobes.size(); ++k)
    errors.run(k, [&] {
      const Lobe& lobe = lobes[k];
      if (lobe_subsamples(lobe.bandwidth, map.height) == 1) {
        projections[k] = project_wide(map, grid, directions, solid_angle, lobe);
      } else {
        Rgb sum;
        for (const LobePixel& p : lobe_pixel_averages(lobe, map.width, map.height))
          sum += (solid_angle[p.y] * p.average) * map.at(p.x, p.y);
        projections[k] = sum;
      }
      progress.advance();
    });
  errors.rethrow();
  return projections;
}

LobeSet solve_lobe_weights(LobeSet lobes, const Eigen::MatrixXd& gram_in, const std::vector<Rgb>& projections,
                           const Rgb* energy) {
  const int n = static_cast<int>(lobes.size());
  Eigen::MatrixXd gram = gram_in;
  // A relative ridge of 1e-12 keeps the Cholesky factorisation defined when lobes coincide;
  // it changes well-posed weights far below the quadrature error.
  if (n > 0) gram.diagonal().array() += 1e-12 * gram.diagonal().maxCoeff();
  Eigen::VectorXd integrals(n);
  for (int k = 0; k < n; ++k) integrals[k] = gaussian_srbf_integral(lobes[k].bandwidth);
  Progress progress(fmt::format("solving the weights of {} lobes", n), 3);
  Eigen::VectorXd previous;  // the channels' solutions are alike: each starts from the last
  for (int channel = 0; channel < 3; ++channel) {
    Eigen::VectorXd b(n);
    for (int k = 0; k < n; ++k) b[k] = channel_of(projections[k], channel);
    const Eigen::VectorXd* start = channel > 0 ? &previous : nullptr;
    const NnlsResult solution = energy ? solve_nnls_with_sum(gram, b, integrals, channel_of(*energy, channel), start)
                                       : solve_nnls(gram, b, start);
    previous = solution.x;
    progress.advance();
    if (!solution.converged)
      fmt::print(stderr, "warning: non-negative least squares stopped at its iteration limit ({} lobes)\n", n);
    for (int k = 0; k < n; ++k) channel_of(lobes[k].weight, channel) = solution.x[k];
  }
  return lobes;
}

LobeSet fit_lobe_weights(const Image& map, LobeSet lobes) {
  const Eigen::MatrixXd gram = lobe_gram(lobes, map.width, map.height);
  const std::vector<Rgb> projections = project_onto_lobes(map, lobes);
  return solve_lobe_weights(std::move(lobes), gram, projections);
}

}  // namespace brt
