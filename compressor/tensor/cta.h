#pragma once
// CTA, clustered tensor approximation: the slices along one mode are clustered and each
// cluster gets its own Tucker model. Clusters start from k-means on the slices; then fitting
// every cluster's model and moving every slice to the cluster that represents it with least
// error alternate until no slice moves or the error stops improving. A cluster left empty is
// re-seeded with the worst-fitted slice. One cluster gives N-SVD.
#include <cstdint>

#include "compressor/tensor/tucker_fit.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

struct CtaOptions {
  TuckerOptions tucker;  // ranks of every cluster's model (the clustered mode's is clamped to its size)
  int mode = 0;
  int clusters = 8;
  int max_iterations = 20;
  std::uint64_t seed = 1;
};

struct CtaStats {
  int iterations = 0;
  std::vector<int> assignment;  // cluster of every slice
};

ClusteredTucker fit_cta(const Tensor& x, const CtaOptions& options, CtaStats* stats = nullptr);

// k-means on the slices along `mode`, computed from their Gram matrix (kernel k-means,
// k-means++ seeding from `seed`): a cluster per slice.
std::vector<int> kmeans_slices(const Eigen::MatrixXd& slice_gram, int clusters, std::uint64_t seed);

}  // namespace brt
