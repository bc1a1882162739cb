#include "compressor/tensor/kmeans.h"

#include <algorithm>
#include <limits>

#include "core/math/random.h"

namespace brt {
namespace {

// Squared distance between slices s and t from the Gram matrix (never negative).
double distance2(const Eigen::MatrixXd& g, int s, int t) { return std::max(0.0, g(s, s) + g(t, t) - 2 * g(s, t)); }

// Slices closer than this (relative to the largest slice energy) count as identical: the
// Gram-matrix distance of two equal slices is rounding noise of that size.
double identical_below(const Eigen::MatrixXd& g) { return 1e-12 * std::max(1e-300, g.diagonal().maxCoeff()); }

// Squared distance of every slice to the mean of each cluster, from the slice Gram matrix.
Eigen::MatrixXd distances_to_means(const Eigen::MatrixXd& g, const std::vector<int>& assignment, int clusters) {
  const Eigen::Index n = g.rows();
  Eigen::MatrixXd member = Eigen::MatrixXd::Zero(n, clusters);
  for (Eigen::Index s = 0; s < n; ++s) member(s, assignment[s]) = 1;
  const Eigen::VectorXd counts = member.colwise().sum().transpose();
  Eigen::MatrixXd cross = g * member;                                // sum over members of <x_s, x_t>
  Eigen::VectorXd within = (member.transpose() * cross).diagonal();  // sum of <x_t, x_u>
  Eigen::MatrixXd d(n, clusters);
  for (int c = 0; c < clusters; ++c)
    for (Eigen::Index s = 0; s < n; ++s)
      d(s, c) = counts[c] == 0 ? std::numeric_limits<double>::infinity()
                               : g(s, s) - 2 * cross(s, c) / counts[c] + within[c] / (counts[c] * counts[c]);
  return d;
}

// k-means++ among the slices; slices identical to a seed are never drawn.
std::vector<int> seed_clusters(const Eigen::MatrixXd& g, int clusters, std::uint64_t seed) {
  return kmeans_plus_plus(static_cast<int>(g.rows()), clusters, seed, identical_below(g),
                          [&](int a, int b) { return distance2(g, a, b); });
}

// Gives every empty cluster the slice farthest from its own cluster's mean, taken from a
// cluster that keeps other members.
void fill_empty_clusters(const Eigen::MatrixXd& g, std::vector<int>& assignment, int clusters) {
  std::vector<int> count(clusters, 0);
  for (const int c : assignment) ++count[c];
  for (int c = 0; c < clusters; ++c) {
    if (count[c] > 0) continue;
    const Eigen::MatrixXd d = distances_to_means(g, assignment, clusters);
    int worst = -1;
    for (int s = 0; s < static_cast<int>(assignment.size()); ++s)
      if (count[assignment[s]] > 1 && (worst < 0 || d(s, assignment[s]) > d(worst, assignment[worst]))) worst = s;
    --count[assignment[worst]];
    assignment[worst] = c;
    count[c] = 1;
  }
}

}  // namespace

std::vector<int> kmeans_slices(const Eigen::MatrixXd& g, int clusters, std::uint64_t seed) {
  const int n = static_cast<int>(g.rows());
  const std::vector<int> seeds = seed_clusters(g, std::min(clusters, n), seed);
  clusters = static_cast<int>(seeds.size());
  std::vector<int> assignment(n);
  for (int s = 0; s < n; ++s) {
    int best = 0;
    for (int c = 1; c < clusters; ++c)
      if (distance2(g, s, seeds[c]) < distance2(g, s, seeds[best])) best = c;
    assignment[s] = best;
  }
  for (int c = 0; c < clusters; ++c) assignment[seeds[c]] = c;  // every cluster starts non-empty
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
  // Lloyd steps can empty a cluster; its model would have no slices to be fitted to.
  fill_empty_clusters(g, assignment, clusters);
  return assignment;
}

}  // namespace brt
