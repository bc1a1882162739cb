#include "compressor/tensor/model_error.h"

#include <cmath>

#include "core/util/error.h"

namespace brt {

ModelError model_error(const Tensor& x, const ClusteredTucker& model) {
  const Tensor y = reconstruct(model);
  double diff = 0, norm = 0, peak = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = double(x[i]) - y[i];
    diff += d * d;
    norm += double(x[i]) * x[i];
    peak = std::max(peak, std::fabs(double(x[i])));
  }
  ModelError e;
  if (!std::isfinite(diff) || !std::isfinite(norm)) {  // NaN, not "error 0, PSNR inf"
    e.relative = e.psnr_db = NAN;
    return e;
  }
  e.relative = norm > 0 ? std::sqrt(diff / norm) : (diff > 0 ? INFINITY : 0.0);
  const double rmse = std::sqrt(diff / static_cast<double>(x.size()));
  e.psnr_db = rmse > 0 ? 20 * std::log10(peak / rmse) : INFINITY;
  return e;
}

ModelError checked_model_error(const Tensor& x, const ClusteredTucker& model, const std::string& what) {
  const ModelError e = model_error(x, model);
  if (std::isnan(e.relative)) throw Error(what + ": the tensor or its compressed model holds non-finite values");
  return e;
}

}  // namespace brt
