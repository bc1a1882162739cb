#include "compressor/tensor/tucker_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/math/eigen_pairs.h"
#include "core/math/random.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

// Relative error of a Tucker model with orthonormal factors: |x|^2 - |core|^2 = |x - xhat|^2.
double relative_error_from_core(double x_norm2, const Tensor& core) {
  if (x_norm2 == 0) return 0;
  return std::sqrt(std::max(0.0, x_norm2 - core.squared_norm()) / x_norm2);
}

// Projects x onto every factor except `skip`; the first product reads x itself, so x (a
// possibly huge tensor) is never copied.
Tensor project_except(const Tensor& x, const std::vector<Eigen::MatrixXd>& factors, int skip) {
  Tensor y;
  for (int m = 0; m < x.order(); ++m)
    if (m != skip) y = mode_product(y.size() ? y : x, factors[m].transpose(), m);
  return y.size() ? y : x;
}

Eigen::MatrixXd leading_eigenvectors(const Eigen::MatrixXd& symmetric, std::size_t rank) {
  return leading_eigenpairs(symmetric, static_cast<Eigen::Index>(rank)).vectors;
}

// x x_n U_n^T for every mode: the core of x in the given factors.
Tensor project_onto_factors(const Tensor& x, const std::vector<Eigen::MatrixXd>& factors) {
  return project_except(x, factors, -1);
}

// SplitMix64 values in [-1, 1): a fixed stream, so randomized factors are reproducible.
double random_sign_value(std::uint64_t key) {
  return 2 * unit_double(splitmix64_finalize(key * kGoldenGamma + 0x632be59bd9b4e019ULL)) - 1.0;
}

// The unfolding X_(n) is the concatenation over `outer` slabs of (dim x inner) blocks.
Eigen::MatrixXd slab(const Tensor& x, int mode, std::size_t o) {
  using RowMajorFloat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const std::size_t dim = x.dim(mode), inner = x.inner(mode);
  return Eigen::Map<const RowMajorFloat>(x.data() + o * dim * inner, dim, inner).cast<double>();
}

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& y) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(y);
  return qr.householderQ() * Eigen::MatrixXd::Identity(y.rows(), y.cols());
}

// Randomized range finder with two power iterations: Q spans the leading left singular
// subspace of X_(n); the factor is Q times the leading eigenvectors of (Q'X)(Q'X)'.
Eigen::MatrixXd randomized_left_vectors(const Tensor& x, int mode, std::size_t rank) {
  const std::size_t dim = x.dim(mode), outer = x.outer(mode), inner = x.inner(mode);
  const Eigen::Index k = static_cast<Eigen::Index>(std::min(dim, rank + 10));
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(dim, k);
  for (std::size_t o = 0; o < outer; ++o) {
    Eigen::MatrixXd omega(inner, k);
    for (std::size_t r = 0; r < inner; ++r)
      for (Eigen::Index c = 0; c < k; ++c) omega(r, c) = random_sign_value((o * inner + r) * k + c);
    y.noalias() += slab(x, mode, o) * omega;
  }
  Eigen::MatrixXd q = orthonormal_columns(y);
  for (int power = 0; power < 2; ++power) {
    y.setZero();
    for (std::size_t o = 0; o < outer; ++o) {
      const Eigen::MatrixXd s = slab(x, mode, o);
      y.noalias() += s * (s.transpose() * q);
    }
    q = orthonormal_columns(y);
  }
  Eigen::MatrixXd small = Eigen::MatrixXd::Zero(k, k);
  for (std::size_t o = 0; o < outer; ++o) {
    const Eigen::MatrixXd b = q.transpose() * slab(x, mode, o);
    small.noalias() += b * b.transpose();
  }
  return q * leading_eigenvectors(small, rank);
}

}  // namespace

Eigen::MatrixXd leading_left_vectors(const Tensor& x, int mode, std::size_t rank, std::size_t gram_limit) {
  if (x.dim(mode) <= gram_limit) return leading_eigenvectors(mode_gram(x, mode), rank);
  Eigen::MatrixXd u = randomized_left_vectors(x, mode, rank);
  sign_by_largest_entry(u);  // as the eigenvectors are
  return u;
}

std::vector<std::size_t> effective_ranks(const Tensor& x, const TuckerOptions& options, bool* clamped) {
  if (!options.ranks.empty() && options.ranks.size() != static_cast<std::size_t>(x.order()))
    throw Error("--ranks: " + std::to_string(options.ranks.size()) + " ranks given, the tensor " +
                shape_text(x.shape()) + " has " + std::to_string(x.order()) + " modes");
  std::vector<std::size_t> ranks(x.order());
  bool any_clamped = false;
  for (int m = 0; m < x.order(); ++m) {
    const std::size_t asked = options.ranks.empty() || options.ranks[m] == 0 ? x.dim(m) : options.ranks[m];
    ranks[m] = std::min(asked, x.dim(m));
    any_clamped = any_clamped || asked > x.dim(m);
  }
  if (clamped) *clamped = any_clamped;
  if (options.error_target <= 0) return ranks;
  // ST-HOSVD's error is at most the sum over modes of the discarded eigenvalues of the
  // mode Gram matrices; give each mode an equal share of the squared error target.
  const double budget = options.error_target * options.error_target * x.squared_norm() / x.order();
  for (int m = 0; m < x.order(); ++m) {
    const Eigen::VectorXd eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(mode_gram(x, m)).eigenvalues();
    // Eigenvalues ascend; keeping the r largest discards the first I - r of them.
    const std::size_t extent = x.dim(m);
    std::size_t keep = ranks[m];
    double discarded = 0;
    for (std::size_t k = 0; k < extent - keep; ++k) discarded += std::max(0.0, eigenvalues[Eigen::Index(k)]);
    while (keep > 1 && discarded + std::max(0.0, eigenvalues[Eigen::Index(extent - keep)]) <= budget) {
      discarded += std::max(0.0, eigenvalues[Eigen::Index(extent - keep)]);
      --keep;
    }
    ranks[m] = std::max<std::size_t>(1, keep);
  }
  return ranks;
}

TuckerModel fit_tucker(const Tensor& x, const TuckerOptions& options) {
  TuckerModel model;
  const std::vector<std::size_t> ranks = effective_ranks(x, options, &model.clamped);
  const double x_norm2 = x.squared_norm();
  const std::size_t limit = options.gram_limit;
  // Sequentially truncated HOSVD: each mode's factor from the tensor already truncated in
  // the previous modes.
  model.factors.resize(x.order());
  Tensor partial;
  for (int m = 0; m < x.order(); ++m) {
    const Tensor& current = m == 0 ? x : partial;
    model.factors[m] = leading_left_vectors(current, m, ranks[m], limit);
    partial = mode_product(current, model.factors[m].transpose(), m);
  }
  model.core = partial;
  model.hosvd_error = model.relative_error = relative_error_from_core(x_norm2, model.core);
  // HOOI: each factor becomes the leading left singular vectors of x projected on all the
  // other factors. Never increases the error.
  Progress progress("HOOI " + shape_text(ranks), static_cast<std::size_t>(options.max_iterations));
  double previous_improvement = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < options.max_iterations && model.relative_error > 0; ++iteration) {
    std::vector<Eigen::MatrixXd> factors = model.factors;
    for (int m = 0; m < x.order(); ++m)
      factors[m] = leading_left_vectors(project_except(x, factors, m), m, ranks[m], limit);
    Tensor core = project_onto_factors(x, factors);
    const double error = relative_error_from_core(x_norm2, core);
    progress.advance(fmt::format("iteration {} relative error {:.6g}", iteration + 1, error));
    if (error > model.relative_error) break;  // rounding: keep the better model
    const double improvement = model.relative_error - error;
    model.factors = std::move(factors);
    model.core = std::move(core);
    model.relative_error = error;
    model.iterations = iteration + 1;
    if (improvement < options.tolerance) break;
    progress.set_remaining(iterations_until_converged(previous_improvement, improvement, options.tolerance,
                                                      options.max_iterations - iteration - 1));
    previous_improvement = improvement;
  }
  return model;
}

}  // namespace brt
