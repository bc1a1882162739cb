// Non-negative least squares: against exhaustive search on small problems, and the KKT
// conditions on large, ill-conditioned and singular ones.
#include "compressor/light/nnls.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

namespace brt {
namespace {

double objective(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(A * x) - b.dot(x);
}

// The optimum by trying every passive set: the feasible unconstrained sub-solution with the
// lowest objective.
Eigen::VectorXd brute_force(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_value = 0;
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> set;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) set.push_back(i);
    Eigen::MatrixXd sub(set.size(), set.size());
    Eigen::VectorXd rhs(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) {
      rhs[i] = b[set[i]];
      for (std::size_t j = 0; j < set.size(); ++j) sub(i, j) = A(set[i], set[j]);
    }
    const Eigen::VectorXd y = sub.ldlt().solve(rhs);
    if ((y.array() < 0).any()) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < set.size(); ++i) x[set[i]] = y[i];
    if (objective(A, b, x) < best_value) {
      best_value = objective(A, b, x);
      best = x;
    }
  }
  return best;
}

void expect_kkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x, double tol) {
  const Eigen::VectorXd gradient = A * x - b;
  const double scale = b.cwiseAbs().maxCoeff() + 1e-300;
  for (int i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], 0);
    EXPECT_GE(gradient[i], -tol * scale);
    if (x[i] > 0) {
      EXPECT_NEAR(gradient[i], 0, tol * scale);
    }
  }
}

Eigen::MatrixXd random_spd(int n, std::mt19937& rng, int rank) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rank, n);
  for (int i = 0; i < rank; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
  return m.transpose() * m;
}

TEST(Nnls, MatchesExhaustiveSearch) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7;
    const Eigen::MatrixXd A = random_spd(n, rng, n + 2);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b[i] = normal(rng);
    const NnlsResult r = solve_nnls(A, b);
    ASSERT_TRUE(r.converged);
    const Eigen::VectorXd expected = brute_force(A, b);
    EXPECT_NEAR(objective(A, b, r.x), objective(A, b, expected), 1e-10 * (1 + std::abs(objective(A, b, expected))));
    EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(Nnls, SatisfiesKktOnLargeProblems) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  const int n = 300;
  const Eigen::MatrixXd A = random_spd(n, rng, n + 50);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = normal(rng);
  const NnlsResult r = solve_nnls(A, b);
  EXPECT_TRUE(r.converged);
  expect_kkt(A, b, r.x, 1e-8);
}

TEST(Nnls, HandlesZeroAndSingularProblems) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(4, 4);
  const NnlsResult zero = solve_nnls(A, Eigen::VectorXd::Zero(4));
  EXPECT_TRUE(zero.converged);
  EXPECT_EQ(zero.x, Eigen::VectorXd::Zero(4));
  // All-negative right-hand side: the optimum is 0.
  EXPECT_EQ(solve_nnls(A, -Eigen::VectorXd::Ones(4)).x, Eigen::VectorXd::Zero(4));
  // Rank 2 in 6 unknowns (duplicated columns), with a small ridge as the fitter adds.
  std::mt19937 rng(5);
  Eigen::MatrixXd singular = random_spd(6, rng, 2);
  singular.diagonal().array() += 1e-12 * singular.diagonal().maxCoeff();
  Eigen::VectorXd b = singular * Eigen::VectorXd::Constant(6, 0.5);
  const NnlsResult r = solve_nnls(singular, b);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.x.allFinite());
  EXPECT_NEAR(objective(singular, b, r.x), objective(singular, b, Eigen::VectorXd::Constant(6, 0.5)),
              1e-8 * std::abs(objective(singular, b, Eigen::VectorXd::Constant(6, 0.5))));
}

// The optimum with g'x = total by trying every passive set: the KKT system of the equality
// on that set, kept when feasible.
Eigen::VectorXd brute_force_with_sum(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& g,
                                     double total) {
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd best;
  double best_value = INFINITY;
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> set;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) set.push_back(i);
    const int m = static_cast<int>(set.size());
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m + 1, m + 1);
    Eigen::VectorXd rhs(m + 1);
    for (int i = 0; i < m; ++i) {
      rhs[i] = b[set[i]];
      k(i, m) = k(m, i) = g[set[i]];
      for (int j = 0; j < m; ++j) k(i, j) = A(set[i], set[j]);
    }
    rhs[m] = total;
    const Eigen::VectorXd y = k.fullPivLu().solve(rhs);
    if ((y.head(m).array() < 0).any()) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < m; ++i) x[set[i]] = y[i];
    if (objective(A, b, x) < best_value) {
      best_value = objective(A, b, x);
      best = x;
    }
  }
  return best;
}

TEST(Nnls, EnergyConstraintMatchesExhaustiveSearch) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> positive(0.1, 2);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6;
    const Eigen::MatrixXd A = random_spd(n, rng, n) + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd b(n), g(n);
    for (int i = 0; i < n; ++i) b[i] = normal(rng), g[i] = positive(rng);
    // Totals below, near and above what the unconstrained optimum holds.
    const double free_total = g.dot(solve_nnls(A, b).x);
    for (const double total : {0.2 * free_total + 0.1, free_total, 3 * free_total + 1}) {
      const NnlsResult r = solve_nnls_with_sum(A, b, g, total);
      EXPECT_NEAR(g.dot(r.x), total, 1e-8 * total) << trial;
      EXPECT_GE(r.x.minCoeff(), 0.0);
      const Eigen::VectorXd expected = brute_force_with_sum(A, b, g, total);
      EXPECT_LT((r.x - expected).norm(), 1e-6 * (1 + expected.norm())) << "trial " << trial << " total " << total;
    }
  }
  // A zero total forces x = 0.
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_EQ(solve_nnls_with_sum(A, Eigen::VectorXd::Ones(3), Eigen::VectorXd::Ones(3), 0).x.norm(), 0.0);
}

}  // namespace
}  // namespace brt
