#include "compressor/tensor/clustered_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compressor/tensor/assemble.h"
#include "compressor/tensor/kmeans.h"
#include "compressor/tensor/slices.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

using Terms = std::vector<std::vector<SliceTerm>>;

// Inner products between the basis slices of clusters c and d:
// unfold(Z_c) (kron over m != mode of U_c^T U_d) unfold(Z_d)^T.
Eigen::MatrixXd cross_gram(const TuckerModel& c, const TuckerModel& d, int mode) {
  Tensor w = d.core;
  for (int m = 0; m < w.order(); ++m)
    if (m != mode) w = mode_product(w, c.factors[m].transpose() * d.factors[m], m);
  return unfold(c.core, mode) * unfold(w, mode).transpose();
}

// Codes slices with the current cluster models, in core coordinates: correlations of every
// slice with every cluster's basis slices, and the Gram matrices between those bases.
class Coder {
 public:
  Coder(const Tensor& x, int mode, const std::vector<TuckerModel>& models, const Eigen::VectorXd& norms2)
      : norms2_(norms2), gram_(models.size(), std::vector<Eigen::MatrixXd>(models.size())) {
    for (std::size_t c = 0; c < models.size(); ++c) {
      correlation_.push_back(project_slices(x, mode, models[c].factors) * unfold(models[c].core, mode).transpose());
      for (std::size_t d = c; d < models.size(); ++d) {
        gram_[c][d] = cross_gram(models[c], models[d], mode);
        gram_[d][c] = gram_[c][d].transpose();
      }
    }
  }

  // The terms of every slice, and its squared residual in `residual`.
  Terms code(int k, double threshold, std::vector<double>& residual) const {
    const int slices = static_cast<int>(norms2_.size());
    Terms terms(slices);
    residual.assign(slices, 0.0);
#pragma omp parallel for schedule(dynamic)
    for (int s = 0; s < slices; ++s) residual[s] = code_slice(s, k, threshold, terms[s]);
    return terms;
  }

 private:
  // Explained energy h . a of the joint least-squares fit of slice s by `chosen`.
  double solve(int s, const std::vector<int>& chosen, Eigen::VectorXd& a) const {
    std::vector<Eigen::Index> start = {0};
    for (const int c : chosen) start.push_back(start.back() + gram_[c][c].rows());
    Eigen::MatrixXd g(start.back(), start.back());
    Eigen::VectorXd h(start.back());
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      h.segment(start[i], start[i + 1] - start[i]) = correlation_[chosen[i]].row(s).transpose();
      for (std::size_t j = 0; j < chosen.size(); ++j)
        g.block(start[i], start[j], start[i + 1] - start[i], start[j + 1] - start[j]) = gram_[chosen[i]][chosen[j]];
    }
    // A relative ridge keeps the solve defined for rank-deficient or overlapping bases.
    g.diagonal().array() += 1e-12 * std::max(1e-300, g.diagonal().maxCoeff());
    a = g.ldlt().solve(h);
    return h.dot(a);
  }

  double code_slice(int s, int k, double threshold, std::vector<SliceTerm>& terms) const {
    const double norm2 = norms2_[s];
    std::vector<int> chosen;
    Eigen::VectorXd coefficients;
    double explained = 0;
    for (int step = 0; step < k && norm2 > 0; ++step) {
      if (norm2 - explained <= threshold * threshold * norm2) break;
      int best = -1;
      double best_explained = explained;
      Eigen::VectorXd best_a;
      for (int c = 0; c < static_cast<int>(gram_.size()); ++c) {
        if (std::find(chosen.begin(), chosen.end(), c) != chosen.end()) continue;
        std::vector<int> trial = chosen;
        trial.push_back(c);
        Eigen::VectorXd a;
        const double e = solve(s, trial, a);
        if (e > best_explained) {
          best = c;
          best_explained = e;
          best_a = a;
        }
      }
      // A term that removes less than float32 storage resolves would only cost run time.
      if (best < 0 || (step > 0 && best_explained - explained <= 1e-8 * norm2)) break;
      chosen.push_back(best);
      explained = best_explained;
      coefficients = best_a;
    }
    if (chosen.empty()) {  // a zero slice: one zero term of the first cluster
      chosen = {0};
      coefficients = Eigen::VectorXd::Zero(gram_[0][0].rows());
    }
    terms.clear();
    Eigen::Index at = 0;
    for (const int c : chosen) {
      const Eigen::Index length = gram_[c][c].rows();
      terms.push_back({c, coefficients.segment(at, length)});
      at += length;
    }
    return std::max(0.0, norm2 - explained);
  }

  const Eigen::VectorXd& norms2_;
  std::vector<Eigen::MatrixXd> correlation_;        // per cluster: slices x R_mode(c)
  std::vector<std::vector<Eigen::MatrixXd>> gram_;  // per pair of clusters
};

// What a term contributes: Z_c x_mode a^T x_m U_c^(m), a tensor whose clustered mode has
// extent 1.
Tensor term_contribution(const TuckerModel& model, int mode, const Eigen::VectorXd& a) {
  Tensor y = mode_product(model.core, a.transpose(), mode);
  for (int m = 0; m < y.order(); ++m)
    if (m != mode) y = mode_product(y, model.factors[m], m);
  return y;
}

// Cluster c fitted to its slices minus their terms from other clusters. A cluster no slice
// uses keeps its model. Each fit starts afresh from ST-HOSVD: starting HOOI from the
// previous factors was measured to settle in worse optima once members change.
std::vector<int> users_of(const Terms& terms, int c) {
  std::vector<int> members;
  for (int s = 0; s < static_cast<int>(terms.size()); ++s)
    for (const SliceTerm& t : terms[s])
      if (t.cluster == c) members.push_back(s);
  return members;
}

TuckerModel fit_cluster(const Tensor& x, int mode, int c, const std::vector<int>& members,
                        const std::vector<TuckerModel>& models, const Terms& terms, const TuckerOptions& options) {
  if (members.empty()) return models[c];
  Tensor target = gather_slices(x, mode, members);
  const std::size_t outer = target.outer(mode), inner = target.inner(mode), count = members.size();
  for (std::size_t k = 0; k < count; ++k)
    for (const SliceTerm& t : terms[members[k]]) {
      if (t.cluster == c) continue;
      const Tensor other = term_contribution(models[t.cluster], mode, t.coefficients);
      for (std::size_t o = 0; o < outer; ++o)
        for (std::size_t i = 0; i < inner; ++i) target[(o * count + k) * inner + i] -= other[o * inner + i];
    }
  return fit_tucker(target, options);
}

// Gives every unused cluster the worst-coded slice among those whose first cluster has
// other slices too.
void reseed_unused(Terms& terms, const std::vector<double>& residual, int clusters,
                   const std::vector<TuckerModel>& models, int mode) {
  std::vector<int> users(clusters, 0), first(terms.size());
  for (std::size_t s = 0; s < terms.size(); ++s) {
    first[s] = terms[s].front().cluster;
    for (const SliceTerm& t : terms[s]) ++users[t.cluster];
  }
  for (int c = 0; c < clusters; ++c) {
    if (users[c] > 0) continue;
    int worst = -1;
    for (int s = 0; s < static_cast<int>(terms.size()); ++s)
      if (users[first[s]] > 1 && (worst < 0 || residual[s] > residual[worst])) worst = s;
    if (worst < 0) return;
    for (const SliceTerm& t : terms[worst]) --users[t.cluster];
    terms[worst] = {{c, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(models[c].core.dim(mode)))}};
    users[c] = 1;
    first[worst] = c;
  }
}

void check_options(const Tensor& x, const ClusteredOptions& o) {
  if (o.mode < 0 || o.mode >= x.order())
    throw Error(fmt::format("--cluster-mode {}: the tensor {} has modes 0..{}", o.mode, shape_text(x.shape()), x.order() - 1));
  const int slices = static_cast<int>(x.dim(o.mode));
  if (o.clusters < 1 || o.clusters > slices)
    throw Error(fmt::format("--clusters {}: expected 1..{} (the slices along mode {})", o.clusters, slices, o.mode));
  if (o.k < 1 || o.k > o.clusters) throw Error(fmt::format("--k {}: expected 1..{} (the clusters)", o.k, o.clusters));
  if (!(o.threshold >= 0 && o.threshold < 1)) throw Error(fmt::format("--threshold {}: expected 0 <= T < 1", o.threshold));
}

}  // namespace

Terms code_slices(const Tensor& x, int mode, const std::vector<TuckerModel>& models, int k, double threshold,
                  std::vector<double>* residual) {
  std::vector<double> local;
  Terms terms = Coder(x, mode, models, mode_gram(x, mode).diagonal()).code(k, threshold, local);
  if (residual) *residual = std::move(local);
  return terms;
}

ClusteredTucker fit_clustered(const Tensor& x, const ClusteredOptions& options, TensorMethod method,
                              ClusteredStats* stats) {
  check_options(x, options);
  const int mode = options.mode, slices = static_cast<int>(x.dim(mode));
  const Eigen::MatrixXd gram = mode_gram(x, mode);
  const Eigen::VectorXd norms2 = gram.diagonal();
  // Start: k-means clusters, every slice a single (not yet solved) term.
  const std::vector<int> initial = kmeans_slices(gram, options.clusters, options.seed);
  Terms terms(slices);
  for (int s = 0; s < slices; ++s) terms[s] = {{initial[s], Eigen::VectorXd()}};
  std::vector<TuckerModel> models(options.clusters);
  std::vector<std::vector<int>> raw_members(options.clusters);  // of fits made from unmodified slices
  double error2 = std::numeric_limits<double>::infinity();
  const double norm2 = norms2.sum();
  Progress progress(fmt::format("{} {} clusters", method_name(method), options.clusters),
                    static_cast<std::size_t>(options.max_iterations) * (options.k > 1 ? 2 : 1));
  int iterations = 0;
  // Alternates fitting and coding with up to k terms per slice while the error improves.
  auto alternate = [&](int k, double threshold) {
    for (int round = 0; round < options.max_iterations; ++round, ++iterations) {
      std::vector<TuckerModel> fitted(options.clusters);
      for (int c = 0; c < options.clusters; ++c) {
        const std::vector<int> members = users_of(terms, c);
        const bool raw = std::all_of(members.begin(), members.end(), [&](int s) { return terms[s].size() == 1; });
        // The same unmodified slices as last time would give the same model again.
        if (raw && !models[c].factors.empty() && raw_members[c] == members) {
          fitted[c] = models[c];
          continue;
        }
        fitted[c] = fit_cluster(x, mode, c, members, models, terms, options.tucker);
        raw_members[c] = raw ? members : std::vector<int>{};
      }
      std::vector<double> residual;
      Terms coded = Coder(x, mode, fitted, norms2).code(k, threshold, residual);
      double total = 0;
      for (const double r : residual) total += r;
      progress.advance(fmt::format("iteration {} relative error {:.6g}", iterations + 1,
                                   norm2 > 0 ? std::sqrt(total / norm2) : 0.0));
      if (!(total < error2 * (1 - 1e-9))) return;  // no better: keep the previous models and terms
      reseed_unused(coded, residual, options.clusters, fitted, mode);
      models = std::move(fitted);
      terms = std::move(coded);
      error2 = total;
    }
  };
  // CTA first; K-CTA then continues from CTA's clusters and only accepts improvements, so it
  // is never worse than CTA (starting K-CTA from k-means lets early mixtures settle in poor
  // optima: measured 0.07 against CTA's 6e-8 on exactly clustered data).
  alternate(1, 0.0);
  if (options.k > 1) alternate(options.k, options.threshold);
  // Re-seeding may have left terms whose model does not exist yet; code once more with the
  // kept models so that every term is a solved one.
  std::vector<double> residual;
  terms = Coder(x, mode, models, norms2).code(options.k, options.threshold, residual);
  if (stats) {
    std::size_t total_terms = 0;
    stats->max_terms = 0;
    stats->first_cluster.assign(slices, 0);
    for (int s = 0; s < slices; ++s) {
      total_terms += terms[s].size();
      stats->max_terms = std::max(stats->max_terms, static_cast<int>(terms[s].size()));
      stats->first_cluster[s] = terms[s].front().cluster;
    }
    stats->iterations = iterations;
    stats->mean_terms = double(total_terms) / slices;
  }
  return assemble_model(method, x.shape(), mode, models, terms);
}

}  // namespace brt
