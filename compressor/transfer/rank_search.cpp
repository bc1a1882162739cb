#include "compressor/transfer/rank_search.h"

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

using Index = Eigen::Index;

// The vertex ranks searched: up to 10x the default 12, a bisection of 7 codings per lobe rank.
constexpr std::size_t kMostVertexRank = 128;
constexpr int kProbeIterations = 3;

FeatureMatrix leading_coordinates(const FeatureMatrix& f, std::size_t blocks, std::size_t rank, std::size_t keep) {
  if (keep == rank) return f;
  FeatureMatrix out(f.rows(), static_cast<Index>(blocks * keep));
  for (std::size_t b = 0; b < blocks; ++b)
    out.middleCols(static_cast<Index>(b * keep), static_cast<Index>(keep)) =
        f.middleCols(static_cast<Index>(b * rank), static_cast<Index>(keep));
  return out;
}

// The energy of lobe coordinate k summed over the blocks and vertices.
std::vector<double> coordinate_energy(const FeatureMatrix& f, std::size_t blocks, std::size_t rank) {
  std::vector<double> e(rank, 0.0);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = 0; k < rank; ++k)
      e[k] += f.col(static_cast<Index>(b * rank + k)).cast<double>().squaredNorm();
  return e;
}

}  // namespace

double TransferCoding::relative_error() const { return norm2 > 0 ? std::sqrt(error2 / norm2) : 0; }

TransferCoding code_transfer(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                             std::size_t keep, const VertexClusterOptions& options, double outside2,
                             TensorMethod method) {
  const std::size_t rank = static_cast<std::size_t>(lobe_basis.cols());
  const FeatureMatrix f = leading_coordinates(features, blocks, rank, keep);
  double dropped = 0;
  if (keep < rank) {
    const std::vector<double> e = coordinate_energy(features, blocks, rank);
    for (std::size_t k = keep; k < rank; ++k) dropped += e[k];
  }
  TransferCoding out;
  out.clusters = cluster_vertices(f, options);
  out.lobe_rank = keep;
  out.vertex_rank = options.rank;
  out.norm2 = out.clusters.norm2 + dropped + outside2;
  out.error2 = out.clusters.residual2 + dropped + outside2;
  out.bytes = model_bytes(clustered_model(out.clusters, blocks, lobe_basis.leftCols(static_cast<Index>(keep)), method));
  return out;
}

TransferCoding cheapest_coding(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                               const VertexClusterOptions& options, double outside2, TensorMethod method,
                               double target) {
  const std::size_t rank = static_cast<std::size_t>(lobe_basis.cols());
  const std::vector<double> e = coordinate_energy(features, blocks, rank);
  double total = outside2;
  for (double v : e) total += v;
  // What the lobe basis leaves out bounds the error from below: a target under it aims at
  // 1.1 times it instead (said by `aimed`).
  const double floor = total > 0 ? std::sqrt(outside2 / total) : 0;
  target = std::max(target, 1.1 * floor);
  const double budget = target * target * total;
  // Probes stop after a few rounds: the alternation only lowers the error, so a probe that
  // reaches the target is one the full coding reaches too; the choice is coded in full.
  VertexClusterOptions probe = options;
  probe.max_iterations = std::min(options.max_iterations, kProbeIterations);
  TransferCoding best, closest;
  bool found = false;
  std::vector<std::size_t> tried;
  for (const double share : {0.25, 0.5, 0.75}) {
    // The fewest leading coordinates whose dropped energy (with what lies outside the basis)
    // is within this share of the budget.
    std::size_t keep = rank;
    double dropped = outside2;
    while (keep > 1 && dropped + e[keep - 1] <= share * budget) dropped += e[--keep];
    if (std::find(tried.begin(), tried.end(), keep) != tried.end()) continue;
    tried.push_back(keep);
    // The lowest vertex rank reaching the target: bisection on [1, most].
    const std::size_t most = std::min<std::size_t>(blocks * keep, kMostVertexRank);
    std::size_t lo = 1, hi = most;
    TransferCoding at_hi;
    bool have_hi = false;
    while (lo < hi) {
      VertexClusterOptions o = probe;
      o.rank = (lo + hi) / 2;
      TransferCoding c = code_transfer(features, blocks, lobe_basis, keep, o, outside2, method);
      if (c.relative_error() <= target) {
        hi = o.rank;
        at_hi = std::move(c);
        have_hi = true;
      } else {
        lo = o.rank + 1;
      }
    }
    if (!have_hi || at_hi.vertex_rank != hi) {
      VertexClusterOptions o = probe;
      o.rank = hi;
      at_hi = code_transfer(features, blocks, lobe_basis, keep, o, outside2, method);
    }
    if (at_hi.relative_error() <= target) {
      if (!found || at_hi.bytes < best.bytes) best = std::move(at_hi);
      found = true;
    } else if (closest.norm2 == 0 || at_hi.relative_error() < closest.relative_error()) {
      closest = std::move(at_hi);
    }
  }
  const TransferCoding& chosen = found ? best : closest;
  VertexClusterOptions o = options;
  o.rank = chosen.vertex_rank;
  TransferCoding out = code_transfer(features, blocks, lobe_basis, chosen.lobe_rank, o, outside2, method);
  out.aimed = target;
  return out;
}

}  // namespace brt
