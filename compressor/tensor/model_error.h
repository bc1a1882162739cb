#pragma once
// How well a compressed model reproduces its tensor, by explicit reconstruction (the cheap
// |x|^2 - |core|^2 estimate is float-limited near 1e-4).
#include <string>

#include "core/tensor/clustered_tucker.h"

namespace brt {

struct ModelError {
  double relative = 0;  // Frobenius |x - xhat| / |x| (infinite when x = 0 and xhat != 0)
  double psnr_db = 0;   // 20 log10(max |x| / RMSE), infinite when exact
};

// Both measures are NaN when the tensor or its reconstruction holds a non-finite value.
ModelError model_error(const Tensor& x, const ClusteredTucker& model);

// model_error, throwing brt::Error naming `what` when it is NaN (a command then fails
// instead of reporting a meaningless error).
ModelError checked_model_error(const Tensor& x, const ClusteredTucker& model, const std::string& what);

}  // namespace brt
