#include "compressor/tensor/slice_coder.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "compressor/tensor/slices.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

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
  SliceTerms code(int k, double threshold, std::vector<double>& residual) const {
    const int slices = static_cast<int>(norms2_.size());
    SliceTerms terms(slices);
    residual.assign(slices, 0.0);
    // Each slice tries every cluster for each of its k terms: a small joint solve each.
    const std::size_t rank = static_cast<std::size_t>(gram_[0][0].rows());
    const std::size_t work = static_cast<std::size_t>(slices) * gram_.size() * k * (rank * rank * rank + 1);
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic) if (worth_parallel(work))
    for (int s = 0; s < slices; ++s)
      errors.run(std::size_t(s), [&] { residual[s] = code_slice(s, k, threshold, terms[s]); });
    errors.rethrow();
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

}  // namespace

SliceTerms code_slices(const Tensor& x, int mode, const std::vector<TuckerModel>& models, const Eigen::VectorXd& norms2,
                       int k, double threshold, std::vector<double>& residual) {
  return Coder(x, mode, models, norms2).code(k, threshold, residual);
}

}  // namespace brt
