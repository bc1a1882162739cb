#pragma once
// N-SVD as a clustered model: one Tucker model (ST-HOSVD + HOOI) whose factor along `mode`
// becomes per-slice coefficients.
#include "compressor/tensor/tucker_fit.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

ClusteredTucker fit_nsvd(const Tensor& x, const TuckerOptions& options, int mode);

}  // namespace brt
