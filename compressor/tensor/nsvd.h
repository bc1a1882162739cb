#pragma once
// N-SVD as a clustered model: one cluster whose slice coefficients along `mode` are the rows
// of that mode's Tucker factor.
#include "compressor/tensor/tucker_fit.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

// Factors of a fitted Tucker model stored as float, except the clustered mode's.
TuckerCluster cluster_from_tucker(const TuckerModel& tucker, int mode);

ClusteredTucker fit_nsvd(const Tensor& x, const TuckerOptions& options, int mode, TuckerModel* fit = nullptr);

}  // namespace brt
