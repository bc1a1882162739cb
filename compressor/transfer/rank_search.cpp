#include "compressor/transfer/rank_search.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace brt {
namespace {

using Index = Eigen::Index;

// The vertex ranks searched: up to 10x the default 12.
constexpr std::size_t kMostVertexRank = 128;
constexpr int kProbeIterations = 3;
constexpr std::size_t kFirstRank = 12;  // the coding whose clusters predict the rest
constexpr std::size_t kSpectrumMembers = 384;

FeatureMatrix leading_coordinates(const FeatureMatrix& f, std::size_t blocks, std::size_t rank, std::size_t keep) {
  if (keep == rank) return f;
  FeatureMatrix out(f.rows(), static_cast<Index>(blocks * keep));
  for (std::size_t b = 0; b < blocks; ++b)
    out.middleCols(static_cast<Index>(b * keep), static_cast<Index>(keep)) =
        f.middleCols(static_cast<Index>(b * rank), static_cast<Index>(keep));
  return out;
}

// The energy of lobe coordinate k summed over the blocks and vertices (row by row: the
// features are stored by rows).
std::vector<double> coordinate_energy(const FeatureMatrix& f, std::size_t blocks, std::size_t rank) {
  std::vector<double> e(rank, 0.0);
  for (Index v = 0; v < f.rows(); ++v) {
    const float* row = f.row(v).data();
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t k = 0; k < rank; ++k) e[k] += double(row[b * rank + k]) * row[b * rank + k];
  }
  return e;
}

// The lowest vertex rank at which coding `f` by the clusters of `coding` would leave at
// most `budget2` (squared, over the features) with each vertex kept in its first cluster:
// then cluster c's error at rank r is the energy beyond the r leading eigenvalues of its
// members' Gram matrix. Coding again lets vertices move to a better cluster, which only
// lowers the error, so the prediction errs high (measured: within a few ranks).
std::size_t predicted_rank(const FeatureMatrix& f, const VertexClusters& coding, double budget2, std::size_t most) {
  std::vector<std::vector<Index>> members(coding.bases.size());
  for (std::size_t v = 0; v < coding.terms.size(); ++v)
    if (!coding.terms[v].empty()) members[static_cast<std::size_t>(coding.terms[v][0].cluster)].push_back(Index(v));
  // Per cluster its spectrum, decreasing, from at most kSpectrumMembers evenly spaced members
  // scaled to all of them (a dense eigensolver is cubic in the members: 10 s at 2500).
  std::vector<Eigen::VectorXd> spectra;
  for (const std::vector<Index>& m : members) {
    if (m.empty()) continue;
    const std::size_t step = (m.size() + kSpectrumMembers - 1) / kSpectrumMembers;
    const Index used = static_cast<Index>((m.size() + step - 1) / step);
    Eigen::MatrixXd rows(used, f.cols());
    for (Index i = 0; i < used; ++i) rows.row(i) = f.row(m[std::size_t(i) * step]).cast<double>();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(rows * rows.transpose(), Eigen::EigenvaluesOnly);
    spectra.push_back(eigen.eigenvalues().reverse().cwiseMax(0.0) * (double(m.size()) / double(used)));
  }
  for (std::size_t r = 1; r < most; ++r) {
    double left = 0;
    for (const Eigen::VectorXd& s : spectra)
      if (Index(r) < s.size()) left += s.tail(s.size() - Index(r)).sum();
    if (left <= budget2) return r;
  }
  return most;
}

}  // namespace

double TransferCoding::relative_error() const { return norm2 > 0 ? std::sqrt(error2 / norm2) : 0; }

TransferCoding code_transfer(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                             std::size_t keep, const VertexClusterOptions& options, double outside2,
                             TensorMethod method, TransferCoding* cta) {
  const std::size_t rank = static_cast<std::size_t>(lobe_basis.cols());
  // All of them: the features themselves, not a copy (3.2 GB at the level-2 bunny).
  const FeatureMatrix kept = keep < rank ? leading_coordinates(features, blocks, rank, keep) : FeatureMatrix();
  const FeatureMatrix& f = keep < rank ? kept : features;
  double dropped = 0;
  if (keep < rank) {
    const std::vector<double> e = coordinate_energy(features, blocks, rank);
    for (std::size_t k = keep; k < rank; ++k) dropped += e[k];
  }
  const auto coding = [&](VertexClusters clusters, TensorMethod m) {
    TransferCoding out;
    out.clusters = std::move(clusters);
    out.multiply_adds = out.clusters.multiply_adds;
    out.lobe_rank = keep;
    out.vertex_rank = options.rank;
    out.norm2 = out.clusters.norm2 + dropped + outside2;
    out.error2 = out.clusters.residual2 + dropped + outside2;
    out.bytes = model_bytes(clustered_model(out.clusters, blocks, lobe_basis.leftCols(static_cast<Index>(keep)), m));
    return out;
  };
  const bool both = cta && options.k > 1;
  VertexClusters first;
  TransferCoding out = coding(cluster_vertices(f, options, both ? &first : nullptr), method);
  if (both) *cta = coding(std::move(first), TensorMethod::Cta);
  return out;
}

TransferCoding cheapest_coding(const FeatureMatrix& features, std::size_t blocks, const Eigen::MatrixXf& lobe_basis,
                               const VertexClusterOptions& options, double outside2, TensorMethod method,
                               double target, TransferCoding* cta) {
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
  // With the CTA coding wanted too, CTA's probes choose the ranks: the CTA coding is then
  // what a CTA search makes, and the K-CTA one is coded at its ranks.
  if (cta) probe.k = 1;
  const TensorMethod probe_method = cta ? TensorMethod::Cta : method;
  std::uint64_t probes = 0;  // their multiply-adds
  const auto coded = [&](std::size_t keep, const VertexClusterOptions& o, double outside, TensorMethod m) {
    TransferCoding c = code_transfer(features, blocks, lobe_basis, keep, o, outside, m);
    probes += c.multiply_adds;
    return c;
  };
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
    // The vertex rank the first coding's clusters predict, then lowered while a coding still
    // reaches the target, or raised until one does (or the cap).
    const std::size_t most = std::min<std::size_t>(blocks * keep, kMostVertexRank);
    VertexClusterOptions o = probe;
    o.rank = std::min(kFirstRank, most);
    const TransferCoding first = coded(keep, o, outside2, probe_method);
    o.rank = predicted_rank(leading_coordinates(features, blocks, rank, keep), first.clusters,
                            budget - (first.norm2 - first.clusters.norm2), most);
    TransferCoding at_hi = coded(keep, o, outside2, probe_method);
    if (at_hi.relative_error() <= target) {  // the prediction errs high: step down while it holds
      while (o.rank > 1) {
        VertexClusterOptions lower = o;
        --lower.rank;
        TransferCoding c = coded(keep, lower, outside2, probe_method);
        if (c.relative_error() > target) break;
        o = lower;
        at_hi = std::move(c);
      }
    } else {
      while (at_hi.relative_error() > target && o.rank < most) {
        o.rank = std::min(most, o.rank + std::max<std::size_t>(1, o.rank / 16));
        at_hi = coded(keep, o, outside2, probe_method);
      }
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
  TransferCoding out = code_transfer(features, blocks, lobe_basis, chosen.lobe_rank, o, outside2, method, cta);
  out.aimed = target;
  if (cta) cta->aimed = target;
  out.multiply_adds += probes;
  return out;
}

}  // namespace brt
