#include "core/math/eigen_pairs.h"

#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <optional>

namespace brt {

void sign_by_largest_entry(Eigen::MatrixXd& vectors) {
  for (Eigen::Index c = 0; c < vectors.cols(); ++c) {
    Eigen::Index largest = 0;
    vectors.col(c).cwiseAbs().maxCoeff(&largest);
    if (vectors(largest, c) < 0) vectors.col(c) = -vectors.col(c);
  }
}

namespace {

using Index = Eigen::Index;

// Below this size the full solver is as fast; above it, its cost (about 9 n^3: 4.5 s at
// n = 2000, where a transfer's largest vertex clusters are and each round refits them)
// is what restarted Lanczos (Spectra) avoids: a few hundred products with the matrix,
// 0.06 s at n = 2000, the same values to 1e-13 of the largest.
constexpr Index kLanczosFrom = 400;

// The `count` largest by restarted Lanczos (decreasing), or nothing when it does not
// converge or cannot run (a zero matrix breaks its tridiagonal step): the caller falls
// back to the full solver. Deterministic: Spectra's start vector comes from a fixed seed.
std::optional<EigenPairs> lanczos(const Eigen::MatrixXd& symmetric, Index count) {
  const Index n = symmetric.rows();
  if (n < kLanczosFrom || 3 * count > n || !(symmetric.diagonal().cwiseAbs().maxCoeff() > 0)) return std::nullopt;
  try {
    Spectra::DenseSymMatProd<double> product(symmetric);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> solver(product, count, std::min(n, 3 * count + 8));
    solver.init();
    const Index converged = solver.compute(Spectra::SortRule::LargestAlge, 1000, 1e-12);
    if (solver.info() != Spectra::CompInfo::Successful || converged < count) return std::nullopt;
    return EigenPairs{solver.eigenvectors(), solver.eigenvalues()};  // already decreasing
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

EigenPairs leading_eigenpairs(const Eigen::MatrixXd& symmetric, Eigen::Index count) {
  if (std::optional<EigenPairs> pairs = lanczos(symmetric, count)) {
    sign_by_largest_entry(pairs->vectors);
    return std::move(*pairs);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  const Eigen::Index n = symmetric.rows();
  EigenPairs out{Eigen::MatrixXd(n, count), Eigen::VectorXd(count)};
  for (Eigen::Index k = 0; k < count; ++k) {  // the solver's order ascends
    out.vectors.col(k) = solver.eigenvectors().col(n - 1 - k);
    out.values[k] = solver.eigenvalues()[n - 1 - k];
  }
  sign_by_largest_entry(out.vectors);
  return out;
}

}  // namespace brt
