#include "compressor/tensor/slices.h"

#include <algorithm>

#include "core/tensor/tensor_ops.h"

namespace brt {

Tensor gather_slices(const Tensor& x, int mode, const std::vector<int>& members) {
  std::vector<std::size_t> shape = x.shape();
  shape[mode] = members.size();
  Tensor out(shape);
  const std::size_t outer = x.outer(mode), inner = x.inner(mode), dim = x.dim(mode);
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t k = 0; k < members.size(); ++k)
      std::copy_n(x.data() + (o * dim + members[k]) * inner, inner, out.data() + (o * members.size() + k) * inner);
  return out;
}

Eigen::MatrixXd project_slices(const Tensor& x, int mode, const std::vector<Eigen::MatrixXd>& factors) {
  // The first product reads x itself: no copy of a possibly huge tensor.
  Tensor projected;
  for (int m = 0; m < x.order(); ++m)
    if (m != mode) projected = mode_product(projected.size() ? projected : x, factors[m].transpose(), m);
  return unfold(projected.size() ? projected : x, mode);
}

}  // namespace brt
