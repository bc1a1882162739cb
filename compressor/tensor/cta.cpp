#include "compressor/tensor/cta.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compressor/tensor/nsvd.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

// SplitMix64: a fixed, portable stream (std:: distributions differ between libraries).
struct Random {
  std::uint64_t state;
  double uniform() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// Squared distance of every slice to the mean of each cluster, from the slice Gram matrix.
Eigen::MatrixXd distances_to_means(const Eigen::MatrixXd& g, const std::vector<int>& assignment, int clusters) {
  const Eigen::Index n = g.rows();
  Eigen::MatrixXd member = Eigen::MatrixXd::Zero(n, clusters);
  for (Eigen::Index s = 0; s < n; ++s) member(s, assignment[s]) = 1;
  const Eigen::VectorXd counts = member.colwise().sum().transpose();
  Eigen::MatrixXd cross = g * member;                      // sum over members of <x_s, x_t>
  Eigen::VectorXd within = (member.transpose() * cross).diagonal();  // sum of <x_t, x_u>
  Eigen::MatrixXd d(n, clusters);
  for (int c = 0; c < clusters; ++c)
    for (Eigen::Index s = 0; s < n; ++s)
      d(s, c) = counts[c] == 0 ? std::numeric_limits<double>::infinity()
                               : g(s, s) - 2 * cross(s, c) / counts[c] + within[c] / (counts[c] * counts[c]);
  return d;
}

// The slices of `members` along `mode`, in order, as a tensor.
Tensor gather_slices(const Tensor& x, int mode, const std::vector<int>& members) {
  std::vector<std::size_t> shape = x.shape();
  shape[mode] = members.size();
  Tensor out(shape);
  const std::size_t outer = x.outer(mode), inner = x.inner(mode), dim = x.dim(mode);
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t k = 0; k < members.size(); ++k)
      std::copy_n(x.data() + (o * dim + members[k]) * inner, inner, out.data() + (o * members.size() + k) * inner);
  return out;
}

struct ClusterFit {
  std::vector<int> members;
  TuckerModel tucker;
};

// Squared error of the best approximation of every slice by cluster c: |x_s|^2 minus the
// squared norm of its projection onto the span of the cluster's basis slices.
Eigen::VectorXd slice_errors(const Tensor& x, int mode, const TuckerModel& tucker, const Eigen::VectorXd& norms2) {
  std::vector<Eigen::MatrixXd> others = tucker.factors;
  Tensor projected = x;
  for (int m = 0; m < x.order(); ++m)
    if (m != mode) projected = mode_product(projected, others[m].transpose(), m);
  const Eigen::MatrixXd p = unfold(projected, mode);     // slices x (other ranks)
  const Eigen::MatrixXd z = unfold(tucker.core, mode);   // R_mode x (other ranks)
  Eigen::MatrixXd zzt = z * z.transpose();
  zzt.diagonal().array() += 1e-12 * std::max(1.0, zzt.diagonal().maxCoeff());
  const Eigen::MatrixXd w = z * p.transpose();           // R_mode x slices
  const Eigen::MatrixXd a = zzt.ldlt().solve(w);
  Eigen::VectorXd errors(x.dim(mode));
  for (Eigen::Index s = 0; s < errors.size(); ++s) errors[s] = std::max(0.0, norms2[s] - w.col(s).dot(a.col(s)));
  return errors;
}

}  // namespace

std::vector<int> kmeans_slices(const Eigen::MatrixXd& g, int clusters, std::uint64_t seed) {
  const int n = static_cast<int>(g.rows());
  clusters = std::min(clusters, n);
  Random random{seed};
  // k-means++: each next seed drawn with probability proportional to its squared distance
  // to the nearest seed so far.
  std::vector<int> seeds = {static_cast<int>(random.uniform() * n)};
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(seeds.size()) < clusters) {
    const int last = seeds.back();
    for (int s = 0; s < n; ++s) nearest[s] = std::min(nearest[s], std::max(0.0, g(s, s) + g(last, last) - 2 * g(s, last)));
    const double total = nearest.sum();
    int pick = 0;
    if (total > 0) {
      double target = random.uniform() * total;
      for (pick = 0; pick < n - 1 && (target -= nearest[pick]) > 0; ++pick) {
      }
    } else {  // all slices equal: any distinct slices will do
      pick = static_cast<int>(seeds.size());
    }
    seeds.push_back(pick);
  }
  std::vector<int> assignment(n);
  for (int s = 0; s < n; ++s) {
    int best = 0;
    for (int c = 1; c < clusters; ++c)
      if (g(s, s) + g(seeds[c], seeds[c]) - 2 * g(s, seeds[c]) < g(s, s) + g(seeds[best], seeds[best]) - 2 * g(s, seeds[best]))
        best = c;
    assignment[s] = best;
  }
  for (int s = 0; s < clusters; ++s) assignment[seeds[s]] = s;  // every cluster starts non-empty
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::MatrixXd d = distances_to_means(g, assignment, clusters);
    bool moved = false;
    for (int s = 0; s < n; ++s) {
      Eigen::Index best = assignment[s];
      d.row(s).minCoeff(&best);
      if (d(s, best) < d(s, assignment[s])) {
        assignment[s] = static_cast<int>(best);
        moved = true;
      }
    }
    if (!moved) break;
  }
  return assignment;
}

ClusteredTucker fit_cta(const Tensor& x, const CtaOptions& options, CtaStats* stats) {
  const int mode = options.mode;
  if (mode < 0 || mode >= x.order())
    throw Error(fmt::format("--cluster-mode {}: the tensor {} has modes 0..{}", mode, shape_text(x.shape()), x.order() - 1));
  const int slices = static_cast<int>(x.dim(mode));
  if (options.clusters < 1 || options.clusters > slices)
    throw Error(fmt::format("--clusters {}: expected 1..{} (the slices along mode {})", options.clusters, slices, mode));
  const Eigen::MatrixXd gram = mode_gram(x, mode);
  const Eigen::VectorXd norms2 = gram.diagonal();
  std::vector<int> assignment = kmeans_slices(gram, options.clusters, options.seed);
  std::vector<ClusterFit> fits(options.clusters);
  auto fit_clusters = [&] {
    for (int c = 0; c < options.clusters; ++c) {
      fits[c].members.clear();
      for (int s = 0; s < slices; ++s)
        if (assignment[s] == c) fits[c].members.push_back(s);
      fits[c].tucker = fit_tucker(gather_slices(x, mode, fits[c].members), options.tucker);
    }
  };
  Progress progress(fmt::format("CTA {} clusters", options.clusters), static_cast<std::size_t>(options.max_iterations));
  double best_error = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (; iterations < options.max_iterations; ++iterations) {
    fit_clusters();
    Eigen::MatrixXd errors(slices, options.clusters);
    for (int c = 0; c < options.clusters; ++c) errors.col(c) = slice_errors(x, mode, fits[c].tucker, norms2);
    std::vector<int> next(slices);
    double total = 0;
    for (int s = 0; s < slices; ++s) {
      Eigen::Index best = assignment[s];
      errors.row(s).minCoeff(&best);
      next[s] = errors(s, best) < errors(s, assignment[s]) ? static_cast<int>(best) : assignment[s];
      total += errors(s, next[s]);
    }
    // Re-seed empty clusters with the worst-fitted slices of clusters that keep others.
    for (int c = 0; c < options.clusters; ++c) {
      if (std::count(next.begin(), next.end(), c) > 0) continue;
      int worst = -1;
      for (int s = 0; s < slices; ++s)
        if (std::count(next.begin(), next.end(), next[s]) > 1 && (worst < 0 || errors(s, next[s]) > errors(worst, next[worst])))
          worst = s;
      if (worst >= 0) next[worst] = c;
    }
    progress.advance();
    const bool improved = total < best_error * (1 - 1e-9);
    best_error = std::min(best_error, total);
    if (next == assignment || !improved) break;
    assignment = next;
  }
  fit_clusters();  // the models of the final assignment
  ClusteredTucker model;
  model.method = TensorMethod::Cta;
  model.shape = x.shape();
  model.mode = mode;
  std::vector<std::size_t> local(slices);
  for (const ClusterFit& f : fits) {
    model.clusters.push_back(cluster_from_tucker(f.tucker, mode));
    for (std::size_t k = 0; k < f.members.size(); ++k) local[f.members[k]] = k;
  }
  for (int s = 0; s < slices; ++s) {
    const Eigen::MatrixXd& u = fits[assignment[s]].tucker.factors[mode];
    model.term_begin.push_back(static_cast<std::uint32_t>(s));
    model.term_cluster.push_back(static_cast<std::uint32_t>(assignment[s]));
    model.term_offset.push_back(static_cast<std::uint32_t>(model.coefficients.size()));
    for (Eigen::Index r = 0; r < u.cols(); ++r) model.coefficients.push_back(static_cast<float>(u(local[s], r)));
  }
  model.term_begin.push_back(static_cast<std::uint32_t>(slices));
  if (stats) *stats = {iterations + 1, assignment};
  return model;
}

}  // namespace brt
