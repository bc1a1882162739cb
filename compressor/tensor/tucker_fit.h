#pragma once
// N-SVD: a Tucker model (core + one orthonormal factor per mode) fitted by sequentially
// truncated HOSVD and refined by HOOI until the relative error improves by less than a
// tolerance. Factors come from the eigenvectors of unfolding Gram matrices, or for very
// long modes from a randomized range finder (Halko, Martinsson & Tropp 2011).
#include <Eigen/Core>
#include <vector>

#include "core/tensor/tensor.h"

namespace brt {

struct TuckerOptions {
  // Ranks per mode; 0 = full. Ranks above a mode's extent are clamped (with a warning
  // from the caller, which sees `clamped`).
  std::vector<std::size_t> ranks;
  // When > 0, ranks are chosen (within `ranks` as upper bounds) as the smallest whose
  // truncated HOSVD error bound meets this relative error.
  double error_target = 0;
  int max_iterations = 50;
  double tolerance = 1e-6;  // HOOI stops when the relative error improves by less
  // Modes longer than this get their factor from a randomized range finder instead of the
  // (extent x extent) Gram matrix of their unfolding.
  std::size_t gram_limit = 4096;
};

struct TuckerModel {
  Tensor core;
  std::vector<Eigen::MatrixXd> factors;  // I_n x R_n, orthonormal columns
  // Relative errors from |x|^2 - |core|^2 (exact for orthonormal factors, but float32
  // values limit it to about 1e-4 near zero): for steering HOOI, not for reporting.
  double hosvd_error = 0;     // after ST-HOSVD
  double relative_error = 0;  // after HOOI
  int iterations = 0;
  bool clamped = false;
};

// The ranks actually used for x: clamped to the extents, or chosen from the error target.
std::vector<std::size_t> effective_ranks(const Tensor& x, const TuckerOptions& options, bool* clamped);

TuckerModel fit_tucker(const Tensor& x, const TuckerOptions& options);

// The `rank` leading left singular vectors of the mode unfolding of x (deterministic signs).
Eigen::MatrixXd leading_left_vectors(const Tensor& x, int mode, std::size_t rank, std::size_t gram_limit);

}  // namespace brt
