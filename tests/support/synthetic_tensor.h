#pragma once
// Tensors of known structure for the tensor tests (exact Tucker tensors, and tensors whose
// slices along a mode come from several distinct Tucker clusters) and their error measure.
#include <cstdint>
#include <vector>

#include "core/tensor/clustered_tucker.h"
#include "core/tensor/tensor.h"

namespace brt::test {

// core (normal random, given ranks) x_m U_m with random orthonormal U_m (shape[m] x ranks[m]).
Tensor random_tucker(const std::vector<std::size_t>& shape, const std::vector<std::size_t>& ranks, std::uint64_t seed);

// `clusters` Tucker tensors of `slices_per_cluster` slices each, concatenated along mode 0;
// slice s belongs to cluster s / slices_per_cluster.
Tensor clustered_tucker_tensor(int clusters, std::size_t slices_per_cluster,
                               const std::vector<std::size_t>& other_shape, const std::vector<std::size_t>& ranks,
                               std::uint64_t seed);

// A hand-made CTA model of a 2 x 3 tensor: one cluster with core [1, 2] (mode 0) and the
// factor rows (1, 0), (0, 1), (1, 1) along mode 1; slice 0 has coefficient 1, slice 1 -1.
// Slice s, column j = coefficient_s * (core . row j).
ClusteredTucker small_cta_model();

// |x - y| / |x| (Frobenius); |x - y| when x is zero.
double relative_error(const Tensor& x, const Tensor& y);

}  // namespace brt::test
