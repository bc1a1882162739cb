#pragma once
// CTA and K-CTA of a transfer along its vertices (docs/design.md, "Compression of the
// transfer"). Every vertex's transfer, already reduced to the object's lobe basis, is one
// feature row f_v. Vertices fall in clusters, each with an orthonormal basis of up to
// `rank` feature vectors (clustered PCA without a mean, so that a term is core x_vertex a
// as in every ClusteredTucker model); a vertex is the sum of its terms, one per cluster it
// uses. The same alternation as the tensor engine's (compressor/tensor/cta.h) but on
// matrices: the engine's k-means and coder work on slice Gram matrices, vertices x
// vertices, which at tens of thousands of vertices is gigabytes; here every step is a
// float matrix product over the features (vertices x clusters' basis vectors).
//  - start: k-means (k-means++ seeds on a fixed subsample, Lloyd steps on all vertices);
//  - fit: each cluster's basis = the leading eigenvectors of what its vertices still need
//    from it (for CTA simply its members);
//  - code: each vertex takes the cluster whose basis explains most of it; K-CTA then adds
//    up to K - 1 further terms greedily, solving the chosen bases jointly.
// Rounds stop when the error improves by less than `tolerance` (relative, squared).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "compressor/distributed/process_group.h"
#include "compressor/tensor/assemble.h"
#include "core/tensor/clustered_tucker.h"

namespace brt {

// One row per vertex, stored by rows: the coder and the fits read vertices whole.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct VertexClusterOptions {
  int clusters = 1;
  std::size_t rank = 12;
  int k = 1;  // most terms per vertex: 1 = CTA
  int max_iterations = 20;
  double tolerance = 1e-4;
  std::uint64_t seed = 1;
  // On several processes (brt-compress-mpi) each does its share of every step, vertex
  // blocks and clusters dealt out in turn, and they exchange the results: the coding is the
  // same at any process count. Every process must hold the same features.
  ProcessGroup* processes = nullptr;
};

struct VertexClusters {
  std::vector<Eigen::MatrixXf> bases;         // per cluster: features x rank_c, orthonormal columns
  std::vector<std::vector<SliceTerm>> terms;  // per vertex
  double norm2 = 0, residual2 = 0;            // |F|^2 and |F - model|^2, in double
  int iterations = 0;
  // k-means++ draws its seeds from `candidates` vertices (every step-th one) and stops when
  // every candidate equals a seed: fewer clusters than asked when the candidates hold
  // fewer distinct transfers (a ground's far vertices all see the same open sky).
  std::size_t candidates = 0;
  // The multiply-adds of its products: k-means, the fits, the coder, the reported error.
  std::uint64_t multiply_adds = 0;
  double seconds = 0;  // wall time of cluster_vertices up to this result (for --cta-output's sidecar)
  double relative_error() const;
};

// features: one row per vertex. Throws brt::Error for a cluster count or K out of range.
// Deterministic at any thread count. With K > 1 and `cta` given, *cta gets the CTA coding
// K-CTA's rounds start from: what the same call at K = 1 returns.
VertexClusters cluster_vertices(const FeatureMatrix& features, const VertexClusterOptions& options,
                                VertexClusters* cta = nullptr);

}  // namespace brt

namespace brt {

// The clusters as a ClusteredTucker model of shape (rows, lobes, vertices) for features
// laid out (row, reduced lobe), the lobe fastest: cluster c's core is its basis, the row
// mode's factor the identity and the lobe mode's `lobe_basis` (lobes x reduced lobes).
ClusteredTucker clustered_model(const VertexClusters& clusters, std::size_t rows, const Eigen::MatrixXf& lobe_basis,
                                TensorMethod method);

}  // namespace brt
