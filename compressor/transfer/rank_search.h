#pragma once
// The vertex coding of one object's transfer, and `transfer --ranks auto` (README
// "brt-compress transfer"): the lobe and vertex ranks that reach a relative error at the
// fewest stored bytes.
//
// Features hold, per vertex, `blocks` (3 x light basis rows) blocks of lobe coordinates in
// the object's lobe basis, whose directions come in decreasing energy: keeping the first
// `keep` of each block is the basis truncated to `keep` directions, and what is dropped is
// exactly the dropped coordinates' energy (the basis is orthonormal in the Gram metric).
// The search tries lobe truncations that spend a quarter, a half and three quarters of the
// squared error budget, each with the lowest vertex rank that reaches the target, and
// keeps the smallest model. The vertex rank: a coding at rank 12, then the rank its
// clusters' spectra predict (rank_search.cpp), lowered by one while a coding still reaches
// the target, or raised by a sixteenth until one does: a few codings near the answer
// instead of a bisection's seven, most of them at high ranks.
#include <Eigen/Core>

#include "compressor/transfer/vertex_clusters.h"

namespace brt {

struct TransferCoding {
  VertexClusters clusters;
  std::size_t lobe_rank = 0, vertex_rank = 0;
  double norm2 = 0, error2 = 0;  // over the sphere, including what the lobe basis leaves out
  std::uint64_t multiply_adds = 0;  // of this coding and, for cheapest_coding, of every probe
  std::size_t bytes = 0;         // of the model
  double aimed = 0;              // cheapest_coding: the error it aimed at
  double relative_error() const;
};

// The features coded by `options` (its rank the vertex rank) with the first `keep` lobe
// coordinates of each block; `outside2` is the energy the lobe basis leaves out already.
// `cta`, with K-CTA (options.k > 1): also the CTA coding its rounds start from.
TransferCoding code_transfer(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                             std::size_t keep, const VertexClusterOptions& options, double outside2,
                             TensorMethod method, TransferCoding* cta = nullptr);

// The cheapest coding with relative error at most `target`, or at most 1.1 times what the
// lobe basis leaves out when that is more; when none reaches it, the most accurate one
// tried (its error says so). With `cta` (K-CTA), CTA codings choose the ranks: *cta is
// then what a CTA search returns, and the result K-CTA at its ranks.
TransferCoding cheapest_coding(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                               const VertexClusterOptions& options, double outside2, TensorMethod method,
                               double target, TransferCoding* cta = nullptr);

}  // namespace brt
