#pragma once
// CTA and K-CTA (clustered and K-clustered tensor approximation): Tucker models clustered
// along one mode.
//
// The slices along `mode` start in k-means clusters (kmeans.h). Then two steps alternate
// while the total error improves:
//  - fit: each cluster's Tucker model is fitted to what its slices still need from it (the
//    slice minus its terms from other clusters; for CTA simply its member slices);
//  - code: each slice chooses up to K clusters (slice_coder.h). A cluster left unused is
//    re-seeded with the worst-coded slice.
// With K = 1 coding is "move every slice to the cluster that represents it with least
// error": that is CTA, and one cluster is N-SVD. K-CTA first runs CTA to convergence, then
// alternates with K terms from there, accepting only improvements: never worse than CTA.
#include <cstdint>

#include "compressor/tensor/tucker_fit.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

struct ClusteredOptions {
  TuckerOptions tucker;  // ranks of every cluster's model; the clustered mode's caps each cluster's terms
  int mode = 0;
  int clusters = 8;
  int k = 1;
  double threshold = 0;
  int max_iterations = 20;  // alternations per phase (CTA, then K-CTA)
  std::uint64_t seed = 1;
};

struct ClusteredStats {
  int clusters = 0;  // used: the requested count capped at the number of distinct slices
  int iterations = 0;
  int max_terms = 0;
  double mean_terms = 0;
  std::vector<int> first_cluster;  // the first (for CTA the only) cluster of every slice
};

// `method` only labels the result (Cta or Kcta). Throws brt::Error for a mode, cluster
// count, K or threshold out of range.
ClusteredTucker fit_clustered(const Tensor& x, const ClusteredOptions& options, TensorMethod method,
                              ClusteredStats* stats = nullptr);

}  // namespace brt
