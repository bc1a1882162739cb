#include "compressor/light/lobe_weights.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "compressor/light/nnls.h"
#include "core/sphere/icosphere.h"
#include "core/sphere/latlong.h"
#include "core/srbf/gaussian.h"
#include "core/util/progress.h"

namespace brt {

LobeSet uniform_lobes(int level) {
  LobeSet lobes;
  const double bandwidth = icosphere_bandwidth(level);
  for (const Vec3& centre : icosphere_directions(level)) lobes.push_back({centre, bandwidth, {}});
  return lobes;
}

std::vector<Rgb> project_onto_lobes(const Image& map, const LobeSet& lobes) {
  const LatLongGrid grid{map.width, map.height};
  std::vector<double> solid_angle(map.height);
  for (int y = 0; y < map.height; ++y) solid_angle[y] = grid.solid_angle(y);
  const std::vector<Vec3> directions = grid.directions();
  std::vector<Rgb> projections(lobes.size());
  Progress progress("projecting map onto " + std::to_string(lobes.size()) + " lobes", lobes.size());
  // One lobe per task with a fixed summation order inside: the same result at any thread count.
#pragma omp parallel for schedule(dynamic, 8)
  for (std::size_t k = 0; k < lobes.size(); ++k) {
    const Lobe& lobe = lobes[k];
    const LobeSupport support = lobe_support(lobe, map.height);
    Rgb sum;
    for (int y = support.first_row; y <= support.last_row; ++y) {
      Rgb row;
      for (int x = 0; x < map.width; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * map.width + x;
        const double d2 = length_squared(directions[p] - lobe.centre);
        if (d2 > support.max_chord_squared) continue;
        row += std::exp(-0.5 * lobe.bandwidth * d2) * map.at(x, y);
      }
      sum += solid_angle[y] * row;
    }
    projections[k] = sum;
    progress.advance();
  }
  return projections;
}

LobeSet fit_lobe_weights(const Image& map, LobeSet lobes) {
  const int n = static_cast<int>(lobes.size());
  Eigen::MatrixXd gram(n, n);
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j)
      gram(i, j) = gram(j, i) = gaussian_srbf_product_integral(lobes[i].centre, lobes[i].bandwidth,
                                                               lobes[j].centre, lobes[j].bandwidth);
  // A relative ridge of 1e-12 keeps the Cholesky factorisation defined when lobes coincide;
  // it changes well-posed weights far below the quadrature error.
  gram.diagonal().array() += 1e-12 * gram.diagonal().maxCoeff();
  const std::vector<Rgb> projections = project_onto_lobes(map, lobes);
  for (int channel = 0; channel < 3; ++channel) {
    Eigen::VectorXd b(n);
    for (int k = 0; k < n; ++k)
      b[k] = channel == 0 ? projections[k].r : channel == 1 ? projections[k].g : projections[k].b;
    const NnlsResult solution = solve_nnls(gram, b);
    if (!solution.converged)
      fmt::print(stderr, "warning: non-negative least squares stopped at its iteration limit ({} lobes)\n", n);
    for (int k = 0; k < n; ++k) {
      double& w = channel == 0 ? lobes[k].weight.r : channel == 1 ? lobes[k].weight.g : lobes[k].weight.b;
      w = solution.x[k];
    }
  }
  return lobes;
}

}  // namespace brt
