// K-CTA (clustered fit with K > 1): K = 1 is CTA; slices that mix two clusters' models are coded far better with
// K = 2 at equal ranks; the threshold trims terms; degenerate input stays finite.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "compressor/tensor/cta.h"
#include "core/tensor/clustered_tucker.h"
#include "tests/support/synthetic_tensor.h"

namespace brt {
namespace {

using test::relative_error;

ClusteredOptions kcta_options(int clusters, int k, std::vector<std::size_t> ranks) {
  ClusteredOptions o;
  o.clusters = clusters;
  o.tucker.ranks = std::move(ranks);
  o.k = k;
  return o;
}

ClusteredTucker fit_kcta(const Tensor& x, const ClusteredOptions& o, ClusteredStats* stats = nullptr) {
  return fit_clustered(x, o, TensorMethod::Kcta, stats);
}

// Two Tucker clusters of 6 slices each along mode 0, then 6 slices that are sums of one
// slice of each.
Tensor mixtures() {
  const Tensor pure = test::clustered_tucker_tensor(2, 6, {8, 7}, {3, 2, 2}, 21);
  Tensor x({18, 8, 7});
  const std::size_t slice = 8 * 7;
  std::copy_n(pure.data(), pure.size(), x.data());
  for (std::size_t j = 0; j < 6; ++j)
    for (std::size_t i = 0; i < slice; ++i) x[(12 + j) * slice + i] = pure[j * slice + i] + pure[(6 + j) * slice + i];
  return x;
}

TEST(Kcta, OneTermIsCta) {
  const Tensor x = test::clustered_tucker_tensor(3, 5, {6, 5}, {4, 3, 3}, 22);
  const ClusteredTucker kcta = fit_kcta(x, kcta_options(3, 1, {2, 2, 2}));
  ClusteredOptions cta = kcta_options(3, 1, {2, 2, 2});
  const ClusteredTucker reference = fit_clustered(x, cta, TensorMethod::Cta);
  EXPECT_LT(relative_error(reconstruct(reference), reconstruct(kcta)), 1e-5);
  EXPECT_EQ(kcta.term_cluster, reference.term_cluster);
}

TEST(Kcta, MixturesOfTwoClustersNeedTwoTerms) {
  const Tensor x = mixtures();
  const double cta_error =
      relative_error(x, reconstruct(fit_clustered(x, kcta_options(2, 1, {3, 2, 2}), TensorMethod::Cta)));
  ClusteredStats stats;
  const ClusteredTucker kcta = fit_kcta(x, kcta_options(2, 2, {3, 2, 2}), &stats);
  const double kcta_error = relative_error(x, reconstruct(kcta));
  EXPECT_LT(kcta_error, 0.5 * cta_error);
  EXPECT_LT(kcta_error, 1e-3);
  EXPECT_LE(stats.max_terms, 2);
  // The run-time bound: no slice costs more than K cluster evaluations.
  EXPECT_LE(element_multiply_adds(kcta), 2 * (12 + 6 + 3));
}

TEST(Kcta, ThresholdStopsAddingTerms) {
  const Tensor x = mixtures();
  ClusteredOptions loose = kcta_options(2, 2, {3, 2, 2});
  loose.threshold = 0.99;  // any first term already leaves less than 99 % of a slice
  ClusteredStats stats;
  fit_kcta(x, loose, &stats);
  EXPECT_EQ(stats.max_terms, 1);
}

TEST(Kcta, ZeroTensorAndBadOptions) {
  const Tensor zero({4, 3, 2});
  const ClusteredTucker model = fit_kcta(zero, kcta_options(2, 2, {1, 1, 1}));
  const Tensor back = reconstruct(model);
  for (std::size_t i = 0; i < back.size(); ++i) ASSERT_EQ(back[i], 0.0f);
  EXPECT_THROW(fit_kcta(zero, kcta_options(2, 0, {1, 1, 1})), std::runtime_error);
}

TEST(Kcta, SameModelAtAnyThreadCount) {
  const Tensor x = mixtures();
  omp_set_num_threads(1);
  const ClusteredTucker one = fit_kcta(x, kcta_options(2, 2, {3, 2, 2}));
  omp_set_num_threads(2);
  const ClusteredTucker two = fit_kcta(x, kcta_options(2, 2, {3, 2, 2}));
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.coefficients, two.coefficients);
  EXPECT_EQ(one.term_cluster, two.term_cluster);
  for (std::size_t c = 0; c < one.clusters.size(); ++c)
    for (std::size_t i = 0; i < one.clusters[c].core.size(); ++i)
      ASSERT_EQ(one.clusters[c].core[i], two.clusters[c].core[i]);
}

TEST(Kcta, NeverWorseThanCtaOnExactClusters) {
  // Exactly clustered data: CTA is exact; more terms per slice must not spoil that,
  // whatever the k-means seed.
  const Tensor x = test::clustered_tucker_tensor(3, 4, {6, 5}, {2, 2, 2}, 31);
  for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
    ClusteredOptions cta = kcta_options(3, 1, {2, 2, 2}), kcta = kcta_options(3, 2, {2, 2, 2});
    cta.seed = kcta.seed = seed;
    const double cta_error = relative_error(x, reconstruct(fit_clustered(x, cta, TensorMethod::Cta)));
    const double kcta_error = relative_error(x, reconstruct(fit_kcta(x, kcta)));
    EXPECT_LE(kcta_error, cta_error + 1e-7) << "seed " << seed;
  }
}

}  // namespace
}  // namespace brt
