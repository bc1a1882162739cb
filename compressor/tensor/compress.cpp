#include "compressor/tensor/compress.h"

#include "compressor/tensor/nsvd.h"

namespace brt {

TensorAsset compress_tensor(const Tensor& x, const CompressionSettings& s, ClusteredStats* stats) {
  TensorAsset asset;
  if (s.method == "nsvd") {
    asset.model = fit_nsvd(x, s.tucker, s.mode);
    return asset;
  }
  const bool kcta = s.method == "kcta";
  ClusteredOptions c;
  c.tucker = s.tucker;
  c.mode = s.mode;
  c.clusters = s.clusters;
  c.k = kcta ? s.k : 1;
  c.threshold = kcta ? s.threshold : 0;
  c.max_iterations = s.cluster_iterations;
  c.seed = s.seed;
  ClusteredStats local;
  ClusteredStats& st = stats ? *stats : local;
  asset.model = fit_clustered(x, c, kcta ? TensorMethod::Kcta : TensorMethod::Cta, &st);
  asset.max_terms = st.max_terms;
  asset.threshold = c.threshold;
  return asset;
}

}  // namespace brt
