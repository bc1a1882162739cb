#pragma once
// The coding step of CTA and K-CTA: each slice along the clustered mode chooses up to K
// cluster models greedily by the residual they remove, the mixing coefficients of all
// chosen clusters solved jointly by least squares after each addition. Adding stops at K
// terms, once the slice's relative residual is at most `threshold`, or when a term would
// remove less than float32 storage resolves. Everything runs in the clusters' core
// coordinates, never on full slices.
#include <vector>

#include "compressor/tensor/assemble.h"
#include "compressor/tensor/tucker_fit.h"

namespace brt {

using SliceTerms = std::vector<std::vector<SliceTerm>>;

// `norms2` holds each slice's squared norm (the diagonal of mode_gram); `residual`
// receives each slice's squared residual. Every model must have been fitted.
SliceTerms code_slices(const Tensor& x, int mode, const std::vector<TuckerModel>& models, const Eigen::VectorXd& norms2,
                       int k, double threshold, std::vector<double>& residual);

}  // namespace brt
