#pragma once
// One entry point for the three methods, as the tensor and material commands and the
// benchmarks choose them: "nsvd" (one Tucker model), "cta" (clusters along `mode`, one
// term per slice) or "kcta" (up to k terms per slice, stopping at `threshold`).
#include <string>

#include "compressor/tensor/cta.h"
#include "core/asset/tensor_asset.h"

namespace brt {

struct CompressionSettings {
  std::string method = "nsvd";
  TuckerOptions tucker;
  int mode = 0;
  int clusters = 8, k = 2, cluster_iterations = 20;
  double threshold = 0;
  std::uint64_t seed = 1;
};

// The fitted model with max_terms and threshold set (errors are the caller's to measure,
// see model_error.h); `stats` receives the clustering statistics of cta and kcta.
TensorAsset compress_tensor(const Tensor& x, const CompressionSettings& settings, ClusteredStats* stats = nullptr);

}  // namespace brt
