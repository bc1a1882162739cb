#include "compressor/tensor/nsvd.h"

#include "compressor/tensor/assemble.h"
#include "compressor/tensor/slice_coder.h"
#include "core/tensor/tensor_ops.h"

namespace brt {

ClusteredTucker fit_nsvd(const Tensor& x, const TuckerOptions& options, int mode) {
  const std::vector<TuckerModel> tucker = {fit_tucker(x, options)};
  // Each slice's coefficients are its least-squares fit by the core's basis slices: at
  // least as good as the rows of the mode's factor, which HOOI last updated before the
  // other factors moved.
  std::vector<double> residual;
  const SliceTerms terms = code_slices(x, mode, tucker, mode_gram(x, mode).diagonal(), 1, 0, residual);
  return assemble_model(TensorMethod::Nsvd, x.shape(), mode, tucker, terms);
}

}  // namespace brt
