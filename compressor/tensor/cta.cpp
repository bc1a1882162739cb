#include "compressor/tensor/cta.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compressor/tensor/assemble.h"
#include "compressor/tensor/kmeans.h"
#include "compressor/tensor/slice_coder.h"
#include "compressor/tensor/slices.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace brt {
namespace {

using Terms = SliceTerms;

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
    throw Error(
        fmt::format("--cluster-mode {}: the tensor {} has modes 0..{}", o.mode, shape_text(x.shape()), x.order() - 1));
  const int slices = static_cast<int>(x.dim(o.mode));
  if (o.clusters < 1 || o.clusters > slices)
    throw Error(fmt::format("--clusters {}: expected 1..{} (the slices along mode {})", o.clusters, slices, o.mode));
  if (o.k < 1 || o.k > o.clusters) throw Error(fmt::format("--k {}: expected 1..{} (the clusters)", o.k, o.clusters));
  if (!(o.threshold >= 0 && o.threshold < 1))
    throw Error(fmt::format("--threshold {}: expected 0 <= T < 1", o.threshold));
}

// The alternation of CTA and K-CTA, one named step per method. State: every cluster's
// model and every slice's terms, the error they reach, and which clusters were last fitted
// to unmodified member slices (those need no refit while their members stay the same).
class Alternation {
 public:
  Alternation(const Tensor& x, const ClusteredOptions& options, const std::vector<int>& initial, int clusters)
      : x_(x),
        options_(options),
        clusters_(clusters),
        norms2_(mode_gram(x, options.mode).diagonal()),
        terms_(initial.size()),
        models_(clusters),
        raw_members_(clusters) {
    for (std::size_t s = 0; s < initial.size(); ++s) terms_[s] = {{initial[s], Eigen::VectorXd()}};
  }

  // Alternates refit and coding with up to k terms per slice while the error improves;
  // each round advances `progress`.
  void run_phase(int k, double threshold, Progress& progress, std::size_t later_rounds) {
    const double norm2 = norms2_.sum();
    double previous_gain = std::numeric_limits<double>::infinity();
    for (int round = 0; round < options_.max_iterations; ++round) {
      std::vector<TuckerModel> fitted = refit_clusters();
      std::vector<double> residual;
      Terms coded = code_slices(x_, options_.mode, fitted, norms2_, k, threshold, residual);
      const double total = sum(residual);
      ++iterations_;
      progress.advance(
          fmt::format("iteration {} relative error {:.6g}", iterations_, norm2 > 0 ? std::sqrt(total / norm2) : 0.0));
      if (!(total < error2_ * (1 - 1e-9))) {  // no better: keep the previous models and terms
        progress.set_remaining(later_rounds);
        return;
      }
      const double gain = norm2 > 0 && std::isfinite(error2_) ? (error2_ - total) / norm2 : 1.0;
      progress.set_remaining(
          later_rounds + iterations_until_converged(previous_gain, gain, 1e-9, options_.max_iterations - round - 1));
      previous_gain = gain;
      reseed_unused(coded, residual, clusters_, fitted, options_.mode);
      models_ = std::move(fitted);
      terms_ = std::move(coded);
      error2_ = total;
    }
  }

  // Re-seeding may have left terms whose model does not exist yet: codes once more with the
  // kept models so that every term is a solved one.
  ClusteredTucker finish(TensorMethod method, int k, double threshold, ClusteredStats* stats) {
    std::vector<double> residual;
    terms_ = code_slices(x_, options_.mode, models_, norms2_, k, threshold, residual);
    if (stats) fill_stats(*stats);
    return assemble_model(method, x_.shape(), options_.mode, models_, terms_);
  }

 private:
  static double sum(const std::vector<double>& v) {
    double total = 0;
    for (const double r : v) total += r;
    return total;
  }

  // Every cluster's model fitted to what its slices still need from it; clusters whose
  // unmodified member slices are the same as at their last fit keep their model.
  std::vector<TuckerModel> refit_clusters() {
    std::vector<TuckerModel> fitted(clusters_);
    for (int c = 0; c < clusters_; ++c) {
      const std::vector<int> members = users_of(terms_, c);
      const bool raw = std::all_of(members.begin(), members.end(), [&](int s) { return terms_[s].size() == 1; });
      if (raw && !models_[c].factors.empty() && raw_members_[c] == members) {
        fitted[c] = models_[c];
        continue;
      }
      fitted[c] = fit_cluster(x_, options_.mode, c, members, models_, terms_, options_.tucker);
      raw_members_[c] = raw ? members : std::vector<int>{};
    }
    return fitted;
  }

  void fill_stats(ClusteredStats& stats) const {
    const int slices = static_cast<int>(terms_.size());
    std::size_t total_terms = 0;
    stats.clusters = clusters_;
    stats.max_terms = 0;
    stats.first_cluster.assign(slices, 0);
    for (int s = 0; s < slices; ++s) {
      total_terms += terms_[s].size();
      stats.max_terms = std::max(stats.max_terms, static_cast<int>(terms_[s].size()));
      stats.first_cluster[s] = terms_[s].front().cluster;
    }
    stats.iterations = iterations_;
    stats.mean_terms = double(total_terms) / slices;
  }

  const Tensor& x_;
  const ClusteredOptions& options_;
  const int clusters_;
  const Eigen::VectorXd norms2_;
  Terms terms_;
  std::vector<TuckerModel> models_;
  std::vector<std::vector<int>> raw_members_;
  double error2_ = std::numeric_limits<double>::infinity();
  int iterations_ = 0;
};

}  // namespace

ClusteredTucker fit_clustered(const Tensor& x, const ClusteredOptions& options, TensorMethod method,
                              ClusteredStats* stats) {
  check_options(x, options);
  const std::vector<int> initial = kmeans_slices(mode_gram(x, options.mode), options.clusters, options.seed);
  // Fewer clusters than asked when the slices have fewer distinct values.
  const int clusters = 1 + *std::max_element(initial.begin(), initial.end());
  const int k = std::min(options.k, clusters);
  Alternation alternation(x, options, initial, clusters);
  Progress progress(fmt::format("{} {} clusters", method_name(method), clusters),
                    static_cast<std::size_t>(options.max_iterations) * (k > 1 ? 2 : 1));
  // CTA first; K-CTA then continues from CTA's clusters and only accepts improvements, so it
  // is never worse than CTA (starting K-CTA from k-means lets early mixtures settle in poor
  // optima: measured 0.07 against CTA's 6e-8 on exactly clustered data).
  const std::size_t kcta_rounds = k > 1 ? options.max_iterations : 0;
  alternation.run_phase(1, 0.0, progress, kcta_rounds);
  if (k > 1) alternation.run_phase(k, options.threshold, progress, 0);
  return alternation.finish(method, k, k > 1 ? options.threshold : 0.0, stats);
}

}  // namespace brt
