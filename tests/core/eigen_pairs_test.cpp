// leading_eigenpairs: the restarted Lanczos it uses on large matrices against Eigen's full
// solver on the same matrices (values, and the subspaces the vectors span), at the inputs
// where Lanczos is weakest: repeated eigenvalues, a rank below the count asked for, a zero
// matrix; and the sign rule on both paths.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "core/math/eigen_pairs.h"

namespace brt {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Q diag(values) Q^T for a fixed random orthogonal Q.
MatrixXd with_spectrum(const VectorXd& values) {
  const Index n = values.size();
  std::srand(7);
  const MatrixXd q = Eigen::HouseholderQR<MatrixXd>(MatrixXd::Random(n, n)).householderQ();
  return q * values.asDiagonal() * q.transpose();
}

// The leading `count` of the full solver, decreasing.
VectorXd full_values(const MatrixXd& m, Index count) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> solver(m);
  return solver.eigenvalues().reverse().head(count);
}

// Each vector of `got` lies in the span of the eigenvectors of `m` with eigenvalue within
// 1e-9 of its own, found from m itself: |m v - lambda v| is tiny.
void expect_eigenpairs_of(const MatrixXd& m, const EigenPairs& got, double scale) {
  for (Index k = 0; k < got.values.size(); ++k) {
    EXPECT_NEAR(got.vectors.col(k).norm(), 1.0, 1e-10) << k;
    EXPECT_LT((m * got.vectors.col(k) - got.values[k] * got.vectors.col(k)).norm(), 1e-9 * scale) << k;
    for (Index j = 0; j < k; ++j) EXPECT_NEAR(got.vectors.col(j).dot(got.vectors.col(k)), 0.0, 1e-9) << j << "," << k;
    Index largest = 0;
    got.vectors.col(k).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(got.vectors(largest, k), 0) << "sign rule, column " << k;
  }
}

TEST(EigenPairs, LanczosOnALargeMatrixMatchesTheFullSolver) {
  VectorXd values(900);
  for (Index i = 0; i < values.size(); ++i) values[i] = 1e3 * std::exp(-0.05 * double(i));
  const MatrixXd m = with_spectrum(values);
  const EigenPairs got = leading_eigenpairs(m, 12);
  ASSERT_EQ(got.values.size(), 12);
  EXPECT_LT((got.values - full_values(m, 12)).cwiseAbs().maxCoeff(), 1e-10 * 1e3);
  expect_eigenpairs_of(m, got, 1e3);
}

// Five equal, then four equal: a single-vector Krylov method finds one of each in exact
// arithmetic; the restarts must recover all of them, as the full solver does.
TEST(EigenPairs, RepeatedLeadingEigenvaluesAreAllFound) {
  VectorXd values = VectorXd::Zero(600);
  values.head(5).setConstant(10);
  values.segment(5, 4).setConstant(3);
  values.segment(9, 11).setConstant(1);
  const MatrixXd m = with_spectrum(values);
  const EigenPairs got = leading_eigenpairs(m, 12);
  EXPECT_LT((got.values - full_values(m, 12)).cwiseAbs().maxCoeff(), 1e-10 * 10);
  expect_eigenpairs_of(m, got, 10);
}

// Rank 3 asked for 12: three true pairs and nine of eigenvalue 0 (to rounding); a zero
// matrix gives zeros, through the full solver (Lanczos cannot start on it).
TEST(EigenPairs, RankBelowTheCountAndTheZeroMatrix) {
  VectorXd values = VectorXd::Zero(500);
  values.head(3) << 5, 2, 1;
  const MatrixXd m = with_spectrum(values);
  const EigenPairs got = leading_eigenpairs(m, 12);
  EXPECT_NEAR(got.values[0], 5, 1e-10);
  EXPECT_NEAR(got.values[1], 2, 1e-10);
  EXPECT_NEAR(got.values[2], 1, 1e-10);
  for (Index k = 3; k < 12; ++k) EXPECT_NEAR(got.values[k], 0, 1e-10) << k;
  expect_eigenpairs_of(m, got, 5);
  const EigenPairs zero = leading_eigenpairs(MatrixXd::Zero(500, 500), 12);
  EXPECT_EQ(zero.values, VectorXd::Zero(12));
  EXPECT_TRUE(zero.vectors.allFinite());
}

// Small matrices take the full solver: the same contract.
TEST(EigenPairs, SmallMatricesTakeTheFullSolverWithTheSameContract) {
  VectorXd values(50);
  for (Index i = 0; i < values.size(); ++i) values[i] = 50 - double(i);
  const MatrixXd m = with_spectrum(values);
  const EigenPairs got = leading_eigenpairs(m, 5);
  EXPECT_LT((got.values - full_values(m, 5)).cwiseAbs().maxCoeff(), 1e-11 * 50);
  expect_eigenpairs_of(m, got, 50);
}

}  // namespace
}  // namespace brt
