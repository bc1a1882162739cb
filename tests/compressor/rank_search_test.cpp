// --ranks auto (compressor/transfer/rank_search.h): truncating the lobe coordinates costs
// exactly their energy, the search reaches its target at the fewest bytes of the codings
// it tries, and a target below what the lobe basis leaves out aims just above that.
#include "compressor/transfer/rank_search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/math/random.h"

namespace brt {
namespace {

using Index = Eigen::Index;

// `vertices` feature rows of `blocks` blocks of `rank` lobe coordinates: every vertex a
// combination of `vertex_rank` fixed vectors (one cluster), coordinate k of each block
// scaled by 0.7^k (a lobe basis in decreasing energy).
FeatureMatrix decaying_features(int vertices, int blocks, int rank, int vertex_rank) {
  SplitMix64 random{11};
  Eigen::MatrixXf basis(blocks * rank, vertex_rank);
  for (Index i = 0; i < basis.size(); ++i) basis.data()[i] = static_cast<float>(2 * random.uniform() - 1);
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < rank; ++k) basis.row(b * rank + k) *= static_cast<float>(std::pow(0.7, k));
  FeatureMatrix f(vertices, blocks * rank);
  for (int v = 0; v < vertices; ++v) {
    Eigen::VectorXf a(vertex_rank);
    for (int k = 0; k < vertex_rank; ++k) a[k] = static_cast<float>(2 * random.uniform() - 1);
    a[0] += 2.5f;
    f.row(v) = (basis * a).transpose();
  }
  return f;
}

Eigen::MatrixXf identity_lobes(int lobes, int rank) { return Eigen::MatrixXf::Identity(lobes, rank); }

TEST(RankSearch, DroppedLobeCoordinatesCostExactlyTheirEnergy) {
  const int blocks = 3, rank = 10;
  const FeatureMatrix f = decaying_features(300, blocks, rank, 4);
  VertexClusterOptions o;
  o.rank = 4;  // the data's own rank: the clustering itself is exact
  const TransferCoding whole = code_transfer(f, blocks, identity_lobes(40, rank), rank, o, 0, TensorMethod::Cta);
  EXPECT_LT(whole.relative_error(), 1e-3);
  const TransferCoding cut = code_transfer(f, blocks, identity_lobes(40, rank), 6, o, 0, TensorMethod::Cta);
  double dropped = 0, total = 0;
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < rank; ++k) {
      const double e = f.col(b * rank + k).cast<double>().squaredNorm();
      total += e;
      if (k >= 6) dropped += e;
    }
  EXPECT_NEAR(cut.norm2, total, 1e-4 * total);
  EXPECT_NEAR(cut.error2, dropped, 1e-3 * dropped + 1e-6 * total);
  EXPECT_EQ(cut.lobe_rank, 6u);
  EXPECT_LT(cut.bytes, whole.bytes);
}

TEST(RankSearch, ReachesTheTargetAtTheFewestBytesOfItsCandidates) {
  const int blocks = 4, rank = 12;
  const FeatureMatrix f = decaying_features(400, blocks, rank, 6);
  VertexClusterOptions o;
  for (const double target : {0.2, 0.05, 0.01}) {
    const TransferCoding c = cheapest_coding(f, blocks, identity_lobes(50, rank), o, 0, TensorMethod::Cta, target);
    EXPECT_LE(c.relative_error(), target) << target;
    EXPECT_DOUBLE_EQ(c.aimed, target);
    // One vertex rank less at the same lobe rank misses the target (the lowest was found),
    // unless it is already 1.
    if (c.vertex_rank > 1) {
      VertexClusterOptions lower = o;
      lower.rank = c.vertex_rank - 1;
      EXPECT_GT(code_transfer(f, blocks, identity_lobes(50, rank), c.lobe_rank, lower, 0, TensorMethod::Cta)
                    .relative_error(),
                target);
    }
    // Every coding at full lobe rank that reaches the target is at least as large.
    VertexClusterOptions same = o;
    same.rank = c.vertex_rank;
    const TransferCoding full = code_transfer(f, blocks, identity_lobes(50, rank), rank, same, 0, TensorMethod::Cta);
    if (full.relative_error() <= target) {
      EXPECT_LE(c.bytes, full.bytes);
    }
  }
}

TEST(RankSearch, ATargetBelowWhatTheLobeBasisLeavesOutAimsJustAboveIt) {
  const int blocks = 2, rank = 8;
  const FeatureMatrix f = decaying_features(200, blocks, rank, 3);
  double total = 0;
  for (Index j = 0; j < f.cols(); ++j) total += f.col(j).cast<double>().squaredNorm();
  const double outside2 = 0.01 * total;  // a floor of about 0.1 of the whole
  VertexClusterOptions o;
  const TransferCoding c =
      cheapest_coding(f, blocks, identity_lobes(30, rank), o, outside2, TensorMethod::Cta, 0.01);
  const double floor = std::sqrt(outside2 / (total + outside2));
  EXPECT_NEAR(c.aimed, 1.1 * floor, 1e-9);
  EXPECT_LE(c.relative_error(), c.aimed);
  EXPECT_GE(c.relative_error(), floor * (1 - 1e-9));
}

}  // namespace
}  // namespace brt
