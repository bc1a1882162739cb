#include "compressor/tensor/kmeans.h"

#include <algorithm>
#include <limits>

namespace brt {
namespace {

// SplitMix64: a fixed, portable stream (std:: distributions differ between libraries).
struct Random {
  std::uint64_t state;
  double uniform() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// Squared distance of every slice to the mean of each cluster, from the slice Gram matrix.
Eigen::MatrixXd distances_to_means(const Eigen::MatrixXd& g, const std::vector<int>& assignment, int clusters) {
  const Eigen::Index n = g.rows();
  Eigen::MatrixXd member = Eigen::MatrixXd::Zero(n, clusters);
  for (Eigen::Index s = 0; s < n; ++s) member(s, assignment[s]) = 1;
  const Eigen::VectorXd counts = member.colwise().sum().transpose();
  Eigen::MatrixXd cross = g * member;                      // sum over members of <x_s, x_t>
  Eigen::VectorXd within = (member.transpose() * cross).diagonal();  // sum of <x_t, x_u>
  Eigen::MatrixXd d(n, clusters);
  for (int c = 0; c < clusters; ++c)
    for (Eigen::Index s = 0; s < n; ++s)
      d(s, c) = counts[c] == 0 ? std::numeric_limits<double>::infinity()
                               : g(s, s) - 2 * cross(s, c) / counts[c] + within[c] / (counts[c] * counts[c]);
  return d;
}

}  // namespace

std::vector<int> kmeans_slices(const Eigen::MatrixXd& g, int clusters, std::uint64_t seed) {
  const int n = static_cast<int>(g.rows());
  clusters = std::min(clusters, n);
  Random random{seed};
  // k-means++: each next seed drawn with probability proportional to its squared distance
  // to the nearest seed so far.
  std::vector<int> seeds = {static_cast<int>(random.uniform() * n)};
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(seeds.size()) < clusters) {
    const int last = seeds.back();
    for (int s = 0; s < n; ++s) nearest[s] = std::min(nearest[s], std::max(0.0, g(s, s) + g(last, last) - 2 * g(s, last)));
    const double total = nearest.sum();
    // All slices equal: any distinct slices will do.
    int pick = static_cast<int>(seeds.size());
    if (total > 0) {
      double target = random.uniform() * total;
      pick = 0;
      while (pick < n - 1 && target >= nearest[pick]) target -= nearest[pick++];
    }
    seeds.push_back(pick);
  }
  std::vector<int> assignment(n);
  for (int s = 0; s < n; ++s) {
    int best = 0;
    for (int c = 1; c < clusters; ++c)
      if (g(s, s) + g(seeds[c], seeds[c]) - 2 * g(s, seeds[c]) < g(s, s) + g(seeds[best], seeds[best]) - 2 * g(s, seeds[best]))
        best = c;
    assignment[s] = best;
  }
  for (int s = 0; s < clusters; ++s) assignment[seeds[s]] = s;  // every cluster starts non-empty
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::MatrixXd d = distances_to_means(g, assignment, clusters);
    bool moved = false;
    for (int s = 0; s < n; ++s) {
      Eigen::Index best = assignment[s];
      d.row(s).minCoeff(&best);
      if (d(s, best) < d(s, assignment[s])) {
        assignment[s] = static_cast<int>(best);
        moved = true;
      }
    }
    if (!moved) break;
  }
  return assignment;
}

}  // namespace brt
