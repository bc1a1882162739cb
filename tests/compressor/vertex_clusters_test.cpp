// CTA and K-CTA along the vertices (compressor/transfer/vertex_clusters.h): exactly
// clustered data recovered, the reported error equal to the model's reconstruction,
// extremes (zero data, one vertex per cluster, HDR scale), K-CTA far better than CTA on
// sums of two clusters, the same result at 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "compressor/transfer/vertex_clusters.h"
#include "core/math/random.h"
#include "core/util/error.h"

namespace brt {
namespace {

// `vertices` rows of dimension d, vertex v a random combination of `rank` fixed random
// vectors of cluster c = v % clusters, the first with a weight in [2, 3] so that clusters
// have distinct means (as transfers do: k-means starts the alternation, which is a local
// search); with `mixed` every odd vertex adds a combination from cluster c + 1.
Eigen::MatrixXf clustered_features(int vertices, int d, int clusters, int rank, bool mixed = false) {
  SplitMix64 random{7};
  std::vector<Eigen::MatrixXf> bases;
  for (int c = 0; c < clusters; ++c) {
    Eigen::MatrixXf b(d, rank);
    for (int i = 0; i < b.size(); ++i) b.data()[i] = static_cast<float>(2 * random.uniform() - 1);
    bases.push_back(b);
  }
  Eigen::MatrixXf f(vertices, d);
  for (int v = 0; v < vertices; ++v) {
    Eigen::VectorXf a(rank), b(rank);
    for (int k = 0; k < rank; ++k) a[k] = static_cast<float>(2 * random.uniform() - 1);
    for (int k = 0; k < rank; ++k) b[k] = static_cast<float>(2 * random.uniform() - 1);
    a[0] += 2.5f;
    Eigen::VectorXf row = bases[v % clusters] * a;
    if (mixed && v % 2 == 1) row += bases[(v + 1) % clusters] * b;
    f.row(v) = row.transpose();
  }
  return f;
}

// |F - reconstruction|^2 through the stored model (rows x lobes from the features with an
// identity lobe basis).
double model_residual2(const VertexClusters& vc, const Eigen::MatrixXf& f) {
  const Eigen::MatrixXf lobes = Eigen::MatrixXf::Identity(f.cols(), f.cols());
  const ClusteredTucker model = clustered_model(vc, 1, lobes, TensorMethod::Cta);
  const Tensor x = reconstruct(model);  // 1 x lobes x vertices
  double r = 0;
  for (Eigen::Index v = 0; v < f.rows(); ++v)
    for (Eigen::Index k = 0; k < f.cols(); ++k) {
      const double d = f(v, k) - x[static_cast<std::size_t>(k * f.rows() + v)];
      r += d * d;
    }
  return r;
}

TEST(VertexClusters, RecoversExactlyClusteredDataAndReportsTheModelsOwnError) {
  const Eigen::MatrixXf f = clustered_features(600, 40, 5, 3);
  VertexClusterOptions o;
  o.clusters = 5;
  o.rank = 3;
  const VertexClusters vc = cluster_vertices(f, o);
  EXPECT_LT(vc.relative_error(), 1e-5);
  EXPECT_NEAR(model_residual2(vc, f), vc.residual2, 1e-6 * vc.norm2);
  // One rank short: the error is real, and still the one the model has.
  o.rank = 2;
  const VertexClusters short_rank = cluster_vertices(f, o);
  EXPECT_GT(short_rank.relative_error(), 0.1);
  EXPECT_NEAR(model_residual2(short_rank, f), short_rank.residual2, 1e-5 * short_rank.norm2);
}

TEST(VertexClusters, ExtremesStayExact) {
  // Zero data: no error, nothing non-finite.
  const VertexClusters zero = cluster_vertices(Eigen::MatrixXf::Zero(50, 8), {3, 4, 1, 20, 1e-4, 1});
  EXPECT_EQ(zero.relative_error(), 0.0);
  for (const Eigen::MatrixXf& b : zero.bases) EXPECT_TRUE(b.allFinite());
  // As many clusters as vertices: every vertex alone, rank 1 is exact.
  const Eigen::MatrixXf f = clustered_features(12, 6, 12, 1);
  const VertexClusters single = cluster_vertices(f, {12, 1, 1, 20, 1e-4, 1});
  EXPECT_LT(single.relative_error(), 1e-6);
  // HDR magnitudes: the relative error does not depend on scale.
  const VertexClusters hdr = cluster_vertices(f * 1e5f, {12, 1, 1, 20, 1e-4, 1});
  EXPECT_LT(hdr.relative_error(), 1e-6);
  // Every vertex the same up to float rounding (a flat plane's transfer), far more
  // features than vertices, a rank above 1: the float Gram's rounding must not become
  // basis vectors (it once made copies of the one direction, and the error 1).
  Eigen::MatrixXf same = clustered_features(1, 3072, 1, 1).replicate(81, 1);
  SplitMix64 random{3};
  for (Eigen::Index i = 0; i < same.size(); ++i) same.data()[i] *= 1 + 1e-6f * float(2 * random.uniform() - 1);
  const VertexClusters flat = cluster_vertices(same, {1, 12, 1, 20, 1e-4, 1});
  EXPECT_LT(flat.relative_error(), 1e-4);
  EXPECT_NEAR(model_residual2(flat, same), flat.residual2, 1e-6 * flat.norm2);
  EXPECT_THROW(cluster_vertices(f, {13, 1, 1, 20, 1e-4, 1}), Error);  // more clusters than vertices
  EXPECT_THROW(cluster_vertices(f, {2, 1, 3, 20, 1e-4, 1}), Error);   // K above the clusters
}

TEST(VertexClusters, KctaCodesSumsOfTwoClustersFarBetterThanCta) {
  const Eigen::MatrixXf f = clustered_features(800, 48, 4, 2, true);
  VertexClusterOptions o;
  o.clusters = 4;
  o.rank = 2;
  const VertexClusters cta = cluster_vertices(f, o);
  o.k = 2;
  const VertexClusters kcta = cluster_vertices(f, o);
  std::printf("CTA %.4g, K-CTA %.4g after %d rounds\n", cta.relative_error(), kcta.relative_error(), kcta.iterations);
  EXPECT_GT(cta.relative_error(), 0.1);  // one cluster of rank 2 cannot hold rank 4
  // Measured 0.185 and 0.049: K-CTA's refits stop at the first round that does not improve
  // (clusters fitted one by one to residual targets are coupled), so not exactly 0.
  EXPECT_LT(kcta.relative_error(), cta.relative_error() / 3);
  EXPECT_NEAR(model_residual2(kcta, f), kcta.residual2, 1e-5 * kcta.norm2);
}

// More clusters at equal ranks never code worse, and the result is always a coding by its
// own bases: clusters the alternation leaves empty are reseeded for the next fit only (a
// reseeded vertex kept with no coefficients counted its whole energy: with a cluster per
// few vertices the small bunny's ground went from 0.033 to 0.277). Vertices with equal
// features get no cluster of their own, and the clusters used are fewer than asked.
TEST(VertexClusters, MoreClustersNeverCodeWorseAndDuplicatesLimitTheirCount) {
  // Features of low dimension (3, as a ground's under an open sky): a few clusters of rank
  // 12 span them all, so with many clusters most lose every member to the first that
  // explains them exactly, and are reseeded.
  const Eigen::MatrixXf f = clustered_features(1500, 30, 1, 3);
  double previous = std::numeric_limits<double>::infinity();
  for (const int clusters : {1, 10, 100, 500}) {
    VertexClusterOptions o;
    o.clusters = clusters;
    o.rank = 12;
    const VertexClusters vc = cluster_vertices(f, o);
    EXPECT_NEAR(vc.residual2, model_residual2(vc, f), 1e-4 * vc.norm2) << clusters;
    EXPECT_LT(vc.relative_error(), 1e-3) << clusters << " clusters";  // rank 12 > 3: exact
    EXPECT_LE(vc.relative_error(), std::max(1e-5, previous * 1.01)) << clusters << " clusters";
    previous = vc.relative_error();
  }
  // Exact duplicates: half the vertices repeat 7 of the others. k-means++ seeds only
  // distinct rows, so 1200 clusters asked for become the 600 distinct ones, coded exactly.
  Eigen::MatrixXf d = clustered_features(1200, 30, 40, 4, true);
  for (Eigen::Index v = 600; v < d.rows(); ++v) d.row(v) = d.row(v % 7);
  VertexClusterOptions all;
  all.clusters = 1200;
  all.rank = 2;
  const VertexClusters vc = cluster_vertices(d, all);
  EXPECT_EQ(vc.bases.size(), 600u);
  EXPECT_EQ(vc.candidates, 1200u);
  EXPECT_LT(vc.relative_error(), 1e-3);
}

TEST(VertexClusters, TheSameAtOneAndTwoThreads) {
  const Eigen::MatrixXf f = clustered_features(1500, 64, 7, 3) + 0.01f * clustered_features(1500, 64, 3, 5);
  VertexClusterOptions o;
  o.clusters = 6;
  o.rank = 3;
  o.k = 2;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const VertexClusters one = cluster_vertices(f, o);
  omp_set_num_threads(2);
  const VertexClusters two = cluster_vertices(f, o);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.residual2, two.residual2);
  ASSERT_EQ(one.bases.size(), two.bases.size());
  for (std::size_t c = 0; c < one.bases.size(); ++c) EXPECT_TRUE(one.bases[c] == two.bases[c]) << "cluster " << c;
  for (std::size_t v = 0; v < one.terms.size(); ++v) {
    ASSERT_EQ(one.terms[v].size(), two.terms[v].size());
    for (std::size_t t = 0; t < one.terms[v].size(); ++t) {
      EXPECT_EQ(one.terms[v][t].cluster, two.terms[v][t].cluster);
      EXPECT_TRUE(one.terms[v][t].coefficients == two.terms[v][t].coefficients);
    }
  }
}

}  // namespace
}  // namespace brt
