#pragma once
// Slices along one mode, shared by CTA and K-CTA: gathering them, and their coordinates in
// a cluster's factors.
#include <Eigen/Core>
#include <vector>

#include "core/tensor/tensor.h"

namespace brt {

// The slices `members` along `mode`, in that order, as a tensor.
Tensor gather_slices(const Tensor& x, int mode, const std::vector<int>& members);

// Row s: slice s of x x_m U_m^T for every m != mode, flattened in C order (the order of
// unfold(core, mode)'s columns).
Eigen::MatrixXd project_slices(const Tensor& x, int mode, const std::vector<Eigen::MatrixXd>& factors);

}  // namespace brt
