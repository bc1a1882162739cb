#pragma once
// k-means on the slices of a tensor along one mode, computed entirely from their Gram
// matrix (kernel k-means): the initial clusters of CTA and K-CTA.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace brt {

// A cluster index per slice; every cluster is non-empty. The cluster count is the
// requested one capped at the number of distinct slices (identical slices cannot seed two
// clusters), so it can be smaller than `clusters`: it is 1 + the largest index.
// k-means++ seeding from a portable random stream keyed by `seed`.
std::vector<int> kmeans_slices(const Eigen::MatrixXd& slice_gram, int clusters, std::uint64_t seed);

}  // namespace brt
