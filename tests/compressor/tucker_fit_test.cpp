// N-SVD: exact recovery of Tucker tensors, HOOI against its HOSVD start, monotone error in
// the ranks, and the edge cases (zero, constant, clamped ranks, duplicated slices).
#include "compressor/tensor/tucker_fit.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>

#include "compressor/tensor/nsvd.h"
#include "core/tensor/clustered_tucker.h"
#include "core/tensor/tensor_ops.h"
#include "tests/support/synthetic_tensor.h"

namespace brt {
namespace {

using test::relative_error;

TuckerOptions with_ranks(std::vector<std::size_t> ranks) {
  TuckerOptions o;
  o.ranks = std::move(ranks);
  return o;
}

TEST(Nsvd, RecoversTuckerTensorsAtTheirTrueRanks) {
  const Tensor x = test::random_tucker({12, 10, 9, 3}, {4, 3, 5, 2}, 1);
  for (int mode = 0; mode < 4; ++mode) {
    const ClusteredTucker model = fit_nsvd(x, with_ranks({4, 3, 5, 2}), mode);
    EXPECT_LT(relative_error(x, reconstruct(model)), 1e-5) << "mode " << mode;
  }
}

TEST(Nsvd, HooiNeverWorseThanHosvdAndErrorFallsWithRank) {
  Tensor x = test::random_tucker({14, 12, 10}, {6, 6, 6}, 2);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 0.05f);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += noise(rng);
  double previous = INFINITY;
  for (std::size_t r = 1; r <= 7; ++r) {
    const TuckerModel fit = fit_tucker(x, with_ranks({r, r, r}));
    EXPECT_LE(fit.relative_error, fit.hosvd_error + 1e-12) << "rank " << r;
    EXPECT_LE(fit.relative_error, previous + 1e-9) << "rank " << r;
    previous = fit.relative_error;
    // The cheap error |x|^2 - |core|^2 is the true one.
    const ClusteredTucker model = fit_nsvd(x, with_ranks({r, r, r}), 0);
    EXPECT_NEAR(relative_error(x, reconstruct(model)), fit.relative_error, 1e-4);
  }
}

TEST(Nsvd, ErrorTargetChoosesSufficientRanks) {
  const Tensor x = test::random_tucker({16, 12, 10}, {3, 2, 4}, 4);
  TuckerOptions o;
  o.error_target = 1e-3;
  bool clamped = true;
  const std::vector<std::size_t> ranks = effective_ranks(x, o, &clamped);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(ranks, (std::vector<std::size_t>{3, 2, 4}));
  EXPECT_LT(fit_tucker(x, o).relative_error, 1e-3);
}

TEST(Nsvd, EdgeCases) {
  // Zero tensor: zero core, orthonormal factors, no NaN.
  const Tensor zero({5, 4, 3});
  const TuckerModel z = fit_tucker(zero, with_ranks({2, 2, 2}));
  EXPECT_EQ(z.relative_error, 0.0);
  for (std::size_t i = 0; i < z.core.size(); ++i) EXPECT_EQ(z.core[i], 0.0f);
  EXPECT_NEAR((z.factors[0].transpose() * z.factors[0] - Eigen::MatrixXd::Identity(2, 2)).norm(), 0, 1e-12);
  // Ranks above the extents are clamped.
  bool clamped = false;
  EXPECT_EQ(effective_ranks(zero, with_ranks({9, 4, 0}), &clamped), (std::vector<std::size_t>{5, 4, 3}));
  EXPECT_TRUE(clamped);
  EXPECT_THROW(effective_ranks(zero, with_ranks({1, 1}), nullptr), std::runtime_error);
  // A constant tensor is rank one.
  Tensor constant({6, 5, 4});
  for (std::size_t i = 0; i < constant.size(); ++i) constant[i] = 2.5f;
  EXPECT_LT(relative_error(constant, reconstruct(fit_nsvd(constant, with_ranks({1, 1, 1}), 0))), 1e-6);
  // Duplicated slices add no rank.
  const Tensor base = test::random_tucker({4, 6, 5}, {2, 2, 2}, 5);
  Tensor doubled({8, 6, 5});
  std::copy_n(base.data(), base.size(), doubled.data());
  std::copy_n(base.data(), base.size(), doubled.data() + base.size());
  EXPECT_LT(relative_error(doubled, reconstruct(fit_nsvd(doubled, with_ranks({2, 2, 2}), 0))), 1e-5);
}

TEST(Nsvd, SameModelAtAnyThreadCount) {
  const Tensor x = test::random_tucker({20, 30, 40}, {5, 5, 5}, 6);
  omp_set_num_threads(1);
  const TuckerModel one = fit_tucker(x, with_ranks({3, 4, 2}));
  omp_set_num_threads(2);
  const TuckerModel two = fit_tucker(x, with_ranks({3, 4, 2}));
  omp_set_num_threads(omp_get_num_procs());
  for (std::size_t i = 0; i < one.core.size(); ++i) ASSERT_EQ(one.core[i], two.core[i]);
  EXPECT_EQ(one.factors[1], two.factors[1]);
}

TEST(Nsvd, RandomizedRangeFinderForLongModesMatchesTheGramPath) {
  Tensor x = test::random_tucker({600, 7, 5}, {4, 3, 2}, 12);
  TuckerOptions gram = with_ranks({4, 3, 2});
  TuckerOptions randomized = gram;
  randomized.gram_limit = 100;  // mode 0 (600 long) takes the randomized path
  const TuckerModel a = fit_tucker(x, gram), b = fit_tucker(x, randomized);
  auto full = [](const TuckerModel& t) {
    Tensor y = t.core;
    for (int m = 0; m < y.order(); ++m) y = mode_product(y, t.factors[m], m);
    return y;
  };
  EXPECT_LT(relative_error(x, full(a)), 1e-5);
  EXPECT_LT(relative_error(x, full(b)), 1e-5);
  // Both factors span the same subspace.
  const Eigen::MatrixXd pa = a.factors[0] * a.factors[0].transpose(), pb = b.factors[0] * b.factors[0].transpose();
  EXPECT_LT((pa - pb).norm(), 1e-5);
  EXPECT_NEAR((b.factors[0].transpose() * b.factors[0] - Eigen::MatrixXd::Identity(4, 4)).norm(), 0, 1e-10);
  // With noise the randomized factor still captures the dominant subspace.
  std::mt19937 rng(13);
  std::normal_distribution<float> noise(0, 1e-3f);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += noise(rng);
  EXPECT_NEAR(relative_error(x, full(fit_tucker(x, randomized))), relative_error(x, full(fit_tucker(x, gram))), 1e-5);
}

}  // namespace
}  // namespace brt
