#pragma once
// k-means on the slices of a tensor along one mode, computed entirely from their Gram
// matrix (kernel k-means): the initial clusters of CTA and K-CTA; and the k-means++
// seeding it shares with the transfer's vertex clusters.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/math/random.h"

namespace brt {

// k-means++ seeds among `n` candidates: the first uniform, each next drawn with
// probability proportional to its squared distance to the nearest seed. A candidate within
// `same` of a seed (identical to one) is never drawn, so the seeding stops early, with
// fewer than `clusters` seeds, once every candidate is. The same seeds for the same `seed`.
// `lower(seed, nearest)` lowers every nearest[s] to candidate s's squared distance to
// candidate `seed` if that is smaller (each entry on its own: in parallel, on several
// processes, as the caller likes).
template <class Lower>
std::vector<int> kmeans_plus_plus_by(int n, int clusters, std::uint64_t seed, double same, Lower lower) {
  SplitMix64 random{seed};
  std::vector<int> seeds = {std::min(n - 1, static_cast<int>(random.uniform() * n))};
  std::vector<double> nearest(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  while (static_cast<int>(seeds.size()) < clusters) {
    lower(seeds.back(), nearest);
    double total = 0;
    for (int s = 0; s < n; ++s) {
      double& d = nearest[static_cast<std::size_t>(s)];
      if (d <= same) d = 0;  // a seed, or identical to one: never drawn
      total += d;
    }
    if (total <= 0) break;
    double target = random.uniform() * total;
    int pick = -1;
    for (int s = 0; s < n; ++s) {
      const double d = nearest[static_cast<std::size_t>(s)];
      if (d <= 0) continue;
      pick = s;  // the last candidate takes whatever rounding leaves of the target
      if (target < d) break;
      target -= d;
    }
    seeds.push_back(pick);
  }
  return seeds;
}

// The same from pairwise squared distances `distance2(a, b)`.
template <class Distance2>
std::vector<int> kmeans_plus_plus(int n, int clusters, std::uint64_t seed, double same, Distance2 distance2) {
  return kmeans_plus_plus_by(n, clusters, seed, same, [&](int s0, std::vector<double>& nearest) {
    for (int s = 0; s < n; ++s)
      nearest[static_cast<std::size_t>(s)] = std::min(nearest[static_cast<std::size_t>(s)], distance2(s, s0));
  });
}

// A cluster index per slice; every cluster is non-empty. The cluster count is the
// requested one capped at the number of distinct slices (identical slices cannot seed two
// clusters), so it can be smaller than `clusters`: it is 1 + the largest index.
// k-means++ seeding from a portable random stream keyed by `seed`.
std::vector<int> kmeans_slices(const Eigen::MatrixXd& slice_gram, int clusters, std::uint64_t seed);

}  // namespace brt
