#pragma once
// Builds the stored model (core/tensor/clustered_tucker.h) from fitted clusters and the
// terms of every slice: what N-SVD, CTA and K-CTA all end with.
#include <Eigen/Core>
#include <vector>

#include "compressor/tensor/tucker_fit.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

struct SliceTerm {
  int cluster;
  Eigen::VectorXd coefficients;  // one per row of the cluster's core along the clustered mode
};

// The clustered mode's factor of every cluster is dropped: the terms carry its role.
ClusteredTucker assemble_model(TensorMethod method, const std::vector<std::size_t>& shape, int mode,
                               const std::vector<TuckerModel>& clusters,
                               const std::vector<std::vector<SliceTerm>>& terms);

}  // namespace brt
