#pragma once
// Mode-n unfolding, n-mode products and unfolding Gram matrices, with double accumulation.
// Parallel where it pays, and always summing in the same order, so results do not depend on
// the thread count.
#include <Eigen/Core>

#include "core/tensor/tensor.h"

namespace brt {

// X_(n): dim(n) rows; column c enumerates the other indices in C order.
Eigen::MatrixXd unfold(const Tensor& x, int mode);
// The inverse of unfold for a tensor of `shape`.
Tensor fold(const Eigen::MatrixXd& unfolded, int mode, const std::vector<std::size_t>& shape);

// y = x x_n m: y(.., j, ..) = sum_i m(j, i) x(.., i, ..); dim n of y is m.rows().
Tensor mode_product(const Tensor& x, const Eigen::MatrixXd& m, int mode);

// X_(n) X_(n)^T.
Eigen::MatrixXd mode_gram(const Tensor& x, int mode);

}  // namespace brt
