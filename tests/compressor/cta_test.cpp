// CTA (clustered fit with K = 1): one cluster is N-SVD; a tensor made of distinct Tucker
// clusters is recovered with its assignment where N-SVD at the same ranks cannot;
// single-slice clusters; determinism; k-means.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "compressor/tensor/cta.h"
#include "compressor/tensor/kmeans.h"
#include "compressor/tensor/nsvd.h"
#include "core/tensor/clustered_tucker.h"
#include "core/tensor/tensor_ops.h"
#include "tests/support/synthetic_tensor.h"

namespace brt {
namespace {

using test::relative_error;

ClusteredOptions cta_options(int clusters, std::vector<std::size_t> ranks) {
  ClusteredOptions o;
  o.clusters = clusters;
  o.tucker.ranks = std::move(ranks);
  return o;
}

TEST(Cta, OneClusterIsNsvd) {
  const Tensor x = test::random_tucker({10, 8, 6}, {4, 4, 4}, 7);
  const ClusteredTucker cta = fit_clustered(x, cta_options(1, {3, 2, 3}), TensorMethod::Cta);
  TuckerOptions o;
  o.ranks = {3, 2, 3};
  EXPECT_LT(relative_error(reconstruct(fit_nsvd(x, o, 0)), reconstruct(cta)), 1e-6);
}

TEST(Cta, RecoversDistinctClustersWhereNsvdCannot) {
  const Tensor x = test::clustered_tucker_tensor(3, 6, {9, 8}, {3, 2, 2}, 8);
  ClusteredStats stats;
  const ClusteredTucker cta = fit_clustered(x, cta_options(3, {3, 2, 2}), TensorMethod::Cta, &stats);
  EXPECT_LT(relative_error(x, reconstruct(cta)), 1e-5);
  EXPECT_EQ(stats.max_terms, 1);
  // The assignment is the construction's, up to renaming clusters.
  for (int s = 0; s < 18; ++s) EXPECT_EQ(stats.first_cluster[s], stats.first_cluster[(s / 6) * 6]) << s;
  EXPECT_EQ(std::set<int>(stats.first_cluster.begin(), stats.first_cluster.end()).size(), 3u);
  TuckerOptions o;
  o.ranks = {3, 2, 2};
  EXPECT_GT(relative_error(x, reconstruct(fit_nsvd(x, o, 0))), 0.1);
}

TEST(Cta, SingleSliceClustersAndDeterminism) {
  const Tensor x = test::clustered_tucker_tensor(4, 1, {7, 6}, {1, 2, 2}, 9);
  const ClusteredTucker a = fit_clustered(x, cta_options(4, {1, 2, 2}), TensorMethod::Cta);
  EXPECT_LT(relative_error(x, reconstruct(a)), 1e-5);
  for (const TuckerCluster& c : a.clusters) EXPECT_EQ(c.core.dim(0), 1u);
  const ClusteredTucker b = fit_clustered(x, cta_options(4, {1, 2, 2}), TensorMethod::Cta);
  EXPECT_EQ(a.coefficients, b.coefficients);
  EXPECT_EQ(a.term_cluster, b.term_cluster);
  EXPECT_THROW(fit_clustered(x, cta_options(5, {1, 2, 2}), TensorMethod::Cta), std::runtime_error);
}

TEST(Cta, KmeansSeparatesObviousGroups) {
  // Slices that are multiples of two orthogonal patterns.
  Tensor x({6, 4});
  for (int s = 0; s < 6; ++s)
    for (int j = 0; j < 4; ++j) x[s * 4 + j] = static_cast<float>((s < 3) == (j < 2) ? 1 + s : 0);
  const std::vector<int> a = kmeans_slices(mode_gram(x, 0), 2, 3);
  EXPECT_EQ(a[0], a[1]);
  EXPECT_EQ(a[1], a[2]);
  EXPECT_EQ(a[3], a[4]);
  EXPECT_NE(a[0], a[3]);
}

// Slices A, A, B (and variants): identical slices cannot seed two clusters.
Tensor slices_of(const std::vector<std::vector<float>>& rows) {
  Tensor x({rows.size(), rows[0].size()});
  for (std::size_t s = 0; s < rows.size(); ++s)
    for (std::size_t j = 0; j < rows[s].size(); ++j) x[s * rows[s].size() + j] = rows[s][j];
  return x;
}

TEST(Cta, RepeatedSlicesCapTheClusterCount) {
  const Tensor aab = slices_of({{1, 2, 0}, {1, 2, 0}, {0, 1, 3}});
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<int> a = kmeans_slices(mode_gram(aab, 0), 3, seed);
    EXPECT_EQ(a[0], a[1]) << seed;
    EXPECT_NE(a[0], a[2]) << seed;
    EXPECT_EQ(*std::max_element(a.begin(), a.end()), 1) << seed;  // two clusters, both used
    ClusteredStats stats;
    ClusteredOptions o = cta_options(3, {1, 3});
    o.seed = seed;
    const ClusteredTucker cta = fit_clustered(aab, o, TensorMethod::Cta, &stats);
    EXPECT_EQ(stats.clusters, 2) << seed;
    EXPECT_LT(relative_error(aab, reconstruct(cta)), 1e-6) << seed;
    o.k = 3;
    EXPECT_LT(relative_error(aab, reconstruct(fit_clustered(aab, o, TensorMethod::Kcta))), 1e-6) << seed;
  }
}

TEST(Cta, AllIdenticalSlicesGiveOneCluster) {
  const Tensor same = slices_of({{0.5f, 1, 2}, {0.5f, 1, 2}, {0.5f, 1, 2}, {0.5f, 1, 2}});
  const std::vector<int> a = kmeans_slices(mode_gram(same, 0), 4, 7);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()), std::set<int>{0});
  ClusteredStats stats;
  ClusteredOptions o = cta_options(4, {1, 3});
  o.k = 2;
  const ClusteredTucker kcta = fit_clustered(same, o, TensorMethod::Kcta, &stats);
  EXPECT_EQ(stats.clusters, 1);
  EXPECT_LT(relative_error(same, reconstruct(kcta)), 1e-6);
  const Tensor zero({3, 4});
  EXPECT_EQ(fit_clustered(zero, cta_options(3, {1, 4}), TensorMethod::Cta, &stats).clusters.size(), 1u);
}

}  // namespace
}  // namespace brt
