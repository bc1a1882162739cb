#include "compressor/transfer/vertex_clusters.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "compressor/tensor/kmeans.h"
#include "core/math/eigen_pairs.h"
#include "core/math/random.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

using Index = Eigen::Index;
constexpr Index kBlock = 256;  // vertices per parallel block

// What this process does of a step on several processes: block or cluster i is process
// i mod count's.
bool owns(const ProcessGroup& group, Index item) { return item % group.count() == group.index(); }

// The vertices of the blocks of kBlock that process p owns, in order.
std::vector<Index> vertices_of(const ProcessGroup& group, Index n, int p) {
  std::vector<Index> out;
  for (Index begin = Index(p) * kBlock; begin < n; begin += Index(group.count()) * kBlock)
    for (Index v = begin; v < std::min(n, begin + kBlock); ++v) out.push_back(v);
  return out;
}

// Each process's results for the items it owns (`items_of(p)`: process p's, in order) on
// every process: put(item, writer) writes this process's, get(item, reader) reads another's.
template <typename ItemsOf, typename Put, typename Get>
void share(ProcessGroup& group, ItemsOf items_of, Put put, Get get) {
  if (group.count() == 1) return;
  ByteWriter mine;
  for (const Index i : items_of(group.index())) put(i, mine);
  const std::vector<std::vector<char>> all = group.all_gather(std::move(mine.bytes));
  for (int p = 0; p < group.count(); ++p) {
    if (p == group.index()) continue;
    ByteReader in{all[std::size_t(p)]};
    for (const Index i : items_of(p)) get(i, in);
  }
}

template <typename Put, typename Get>
void share_vertices(ProcessGroup& group, Index n, Put put, Get get) {
  share(group, [&](int p) { return vertices_of(group, n, p); }, put, get);
}

template <typename Put, typename Get>
void share_clusters(ProcessGroup& group, int clusters, Put put, Get get) {
  share(
      group,
      [&](int p) {
        std::vector<Index> out;
        for (Index c = p; c < clusters; c += group.count()) out.push_back(c);
        return out;
      },
      put, get);
}

// a * b by fixed blocks of a's rows, each product on one thread: Eigen's own threading
// chooses its blocking by thread count, which would change float sums with --threads.
// With `group`, only the blocks this process owns (the other rows are left unset).
Eigen::MatrixXf blocked_product(const FeatureMatrix& a, const Eigen::MatrixXf& b, const ProcessGroup* group = nullptr) {
  Eigen::MatrixXf out(a.rows(), b.cols());
  const Index blocks = (a.rows() + kBlock - 1) / kBlock;
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic)
  for (Index k = 0; k < blocks; ++k)
    errors.run(std::size_t(k), [&] {
      if (group && !owns(*group, k)) return;
      const Index begin = k * kBlock, rows = std::min(kBlock, a.rows() - begin);
      out.middleRows(begin, rows).noalias() = a.middleRows(begin, rows) * b;
    });
  errors.rethrow();
  return out;
}

// Gram-Schmidt in double, columns in order: each made orthogonal to those before it and of
// unit length, or zero when no more than `shortest` of it is left (a zero column stays zero).
Eigen::MatrixXf orthonormal_in_order(Eigen::MatrixXd basis, double shortest) {
  for (Index k = 0; k < basis.cols(); ++k) {
    for (Index j = 0; j < k; ++j) basis.col(k) -= basis.col(j).dot(basis.col(k)) * basis.col(j);
    const double length = basis.col(k).norm();
    if (length > shortest)
      basis.col(k) /= length;
    else
      basis.col(k).setZero();
  }
  return basis.cast<float>();
}

// An orthonormal basis of up to `rank` leading principal directions of the rows of
// `targets` (no mean removed). Works on the smaller of the two Gram matrices, a float
// product: its eigenvalues below 1e-6 of the largest are rounding (an exactly rank-1
// cluster shows eigenvalues of 1e-7 of the first), so those directions become zero
// columns, whose coefficients are then zero; the others are made orthonormal again in
// order (Gram-Schmidt in double), since the coder takes |B^T f|^2 as the energy B explains.
Eigen::MatrixXf principal_basis(const Eigen::MatrixXf& targets, std::size_t rank) {
  const Index n = targets.rows(), d = targets.cols();
  const Index q = std::max<Index>(1, std::min<Index>({static_cast<Index>(rank), n, d}));
  const EigenPairs pairs = leading_eigenpairs(
      (n < d ? Eigen::MatrixXf(targets * targets.transpose()) : Eigen::MatrixXf(targets.transpose() * targets))
          .cast<double>(),
      q);
  const Eigen::VectorXd values = pairs.values.cwiseMax(0.0);
  Eigen::MatrixXd basis = n < d ? Eigen::MatrixXd(targets.transpose().cast<double>() * pairs.vectors) : pairs.vectors;
  const double negligible = 1e-6 * std::max(1e-300, values[0]);
  for (Index k = 0; k < q; ++k)
    if (values[k] <= negligible) basis.col(k).setZero();
  return orthonormal_in_order(std::move(basis), 0);
}

// One step of subspace iteration from `start` (orthonormal columns, or zero ones): the span
// of T^T T start for T the targets, made orthonormal in order (Gram-Schmidt in double; a
// column with little left becomes zero). It explains at least as much of the targets as
// `start` (the Ritz values of a positive semidefinite matrix do not fall), for two products
// instead of a Gram matrix and its eigensolver: K-CTA's rounds refine the bases they start
// from, where at 400 members a cluster's eigensolver is most of a round.
Eigen::MatrixXf refined_basis(const Eigen::MatrixXf& targets, const Eigen::MatrixXf& start) {
  Eigen::MatrixXd basis = (targets.transpose() * Eigen::MatrixXf(targets * start)).cast<double>();
  const double largest = basis.cols() > 0 ? basis.colwise().norm().maxCoeff() : 0;
  return orthonormal_in_order(std::move(basis), 1e-6 * largest);
}

// A^T A for A every cluster's basis side by side (columns from start[c]): a row block per
// cluster, each on one thread, so the sums do not depend on the thread count; each process
// computes its clusters' blocks.
Eigen::MatrixXf basis_products(const Eigen::MatrixXf& all, const std::vector<Index>& start, ProcessGroup& group) {
  Eigen::MatrixXf out(all.cols(), all.cols());
  const int clusters = static_cast<int>(start.size()) - 1;
  const auto block = [&](Index c) {
    const Index begin = start[std::size_t(c)];
    return out.middleRows(begin, start[std::size_t(c) + 1] - begin);
  };
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic)
  for (int c = 0; c < clusters; ++c)
    errors.run(std::size_t(c), [&] {
      if (!owns(group, c)) return;
      const Index begin = start[std::size_t(c)], width = start[std::size_t(c) + 1] - begin;
      block(c).noalias() = all.middleCols(begin, width).transpose() * all;
    });
  errors.rethrow();
  share_clusters(
      group, clusters, [&](Index c, ByteWriter& w) { w.put_matrix(block(c)); },
      [&](Index c, ByteReader& r) { block(c) = r.get_matrix<Eigen::MatrixXf>(); });
  return out;
}

// k-means++ seeds drawn from a fixed subsample (every step-th vertex), then Lloyd steps on
// every vertex with distances |f|^2 - 2 f.c + |c|^2 from one matrix product per step.
std::vector<int> kmeans(const FeatureMatrix& f, const Eigen::VectorXd& norms2, int clusters, std::uint64_t seed,
                        std::size_t& candidates, std::atomic<std::uint64_t>& multiply_adds, ProcessGroup& group) {
  const Index n = f.rows(), step = std::max<Index>(1, n / 4096);
  std::vector<Index> sample;
  for (Index v = 0; v < n; v += step) sample.push_back(v);
  candidates = sample.size();
  // (Stops early once every sampled vertex equals a seed.) Each new seed's distances: the
  // candidates of this process's blocks, in parallel, then exchanged.
  const Index m = static_cast<Index>(sample.size());
  const std::vector<Index> own = vertices_of(group, m, group.index());
  const std::vector<int> seeds =
      kmeans_plus_plus_by(static_cast<int>(m), clusters, seed, 0.0, [&](int s0, std::vector<double>& nearest) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < own.size(); ++i) {
          double& d = nearest[std::size_t(own[i])];
          d = std::min(d, (f.row(sample[std::size_t(own[i])]) - f.row(sample[std::size_t(s0)])).cast<double>().squaredNorm());
        }
        share_vertices(
            group, m, [&](Index s, ByteWriter& w) { w.put(nearest[std::size_t(s)]); },
            [&](Index s, ByteReader& r) { nearest[std::size_t(s)] = r.get<double>(); });
      });
  const int k = static_cast<int>(seeds.size());
  Eigen::MatrixXf centres(k, f.cols());
  for (int c = 0; c < k; ++c) centres.row(c) = f.row(sample[std::size_t(seeds[std::size_t(c)])]);
  std::vector<int> assignment(static_cast<std::size_t>(n), -1);
  const std::vector<Index> mine = vertices_of(group, n, group.index());
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Eigen::MatrixXf cross = blocked_product(f, Eigen::MatrixXf(centres.transpose()), &group);
    multiply_adds += std::uint64_t(mine.size()) * std::uint64_t(f.cols()) * std::uint64_t(k);
    const Eigen::VectorXd centre_norms2 = centres.cast<double>().rowwise().squaredNorm();
    std::vector<int> next = assignment;
    for (const Index v : mine) {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = norms2[v] - 2.0 * cross(v, c) + centre_norms2[c];
        if (d < best_d) best_d = d, best = c;
      }
      next[std::size_t(v)] = best;
    }
    share_vertices(
        group, n, [&](Index v, ByteWriter& w) { w.put(next[std::size_t(v)]); },
        [&](Index v, ByteReader& r) { next[std::size_t(v)] = r.get<int>(); });
    const bool moved = next != assignment;
    assignment = std::move(next);
    if (!moved) break;
    // A cluster's centre is summed by the process that owns the cluster, over its members
    // in vertex order: the same sums at any process count.
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, f.cols());
    std::vector<int> counts(k, 0);
    for (Index v = 0; v < n; ++v) {
      if (owns(group, assignment[v])) sums.row(assignment[v]) += f.row(v).cast<double>();
      ++counts[assignment[v]];
    }
    for (int c = 0; c < k; ++c)
      if (counts[c] > 0 && owns(group, c)) centres.row(c) = (sums.row(c) / counts[c]).cast<float>();
    share_clusters(
        group, k,
        [&](Index c, ByteWriter& w) {
          const Eigen::VectorXf centre = centres.row(c).transpose();  // a row is strided
          w.put(centre.data(), std::size_t(centre.size()));
        },
        [&](Index c, ByteReader& r) {
          Eigen::VectorXf centre(centres.cols());
          r.get(centre.data(), std::size_t(centre.size()));
          centres.row(c) = centre.transpose();
        });
  }
  return assignment;
}

// Alternating fit and code; state: every cluster's basis and every vertex's terms.
class Alternation {
 public:
  Alternation(const FeatureMatrix& f, const VertexClusterOptions& o)
      : f_(f), o_(o), group_(o.processes ? *o.processes : single_process()) {
    mine_ = vertices_of(group_, f.rows(), group_.index());
    norms2_.resize(f.rows());
    for (const Index v : mine_) norms2_[v] = f.row(v).cast<double>().squaredNorm();
    share_vertices(
        group_, f.rows(), [&](Index v, ByteWriter& w) { w.put(norms2_[v]); },
        [&](Index v, ByteReader& r) { norms2_[v] = r.get<double>(); });
    const std::vector<int> start = kmeans(f, norms2_, o.clusters, o.seed, candidates_, multiply_adds_, group_);
    clusters_ = 1 + *std::max_element(start.begin(), start.end());
    assignment_.resize(start.size());
    for (std::size_t v = 0; v < start.size(); ++v) assignment_[v] = {{start[v], {}}};
  }

  // Fit every cluster to its members, code every vertex by the fitted bases, and keep the
  // result while the error falls. The kept state (bases_, terms_) is always a coding by
  // those bases; clusters left empty are reseeded only in the assignment the next fit
  // starts from (a reseeded vertex has no coefficients in its new cluster's old basis: kept
  // as it was, it added its whole energy to the error, which is how --clusters 4000 made
  // the small bunny's ground 0.277 from the ground truth instead of 0.033).
  // At most `rounds` rounds; returns how many it took.
  int run_phase(int k, int rounds, Progress& progress) {
    if (!terms_.empty()) assignment_ = terms_;
    for (int round = 0; round < rounds; ++round) {
      std::vector<Eigen::MatrixXf> bases = fit(assignment_, k > 1);
      std::vector<double> residual;
      std::vector<std::vector<SliceTerm>> terms = code(bases, k, residual);
      double total = 0;
      for (const double r : residual) total += r;
      ++iterations_;
      const double norm2 = norms2_.sum();
      progress.advance(
          fmt::format("iteration {} relative error {:.5g}", iterations_, norm2 > 0 ? std::sqrt(total / norm2) : 0.0));
      if (!(total < error2_)) return round + 1;
      const bool converged = error2_ - total <= o_.tolerance * error2_;
      bases_ = std::move(bases);
      terms_ = std::move(terms);
      error2_ = total;
      if (converged) return round + 1;
      assignment_ = terms_;
      reseed_empty(assignment_, residual, bases_);
    }
    return rounds;
  }

  VertexClusters finish() {
    VertexClusters out;
    out.bases = bases_;
    out.terms = terms_;
    out.norm2 = norms2_.sum();
    out.iterations = iterations_;
    out.candidates = candidates_;
    // The reported error from the reconstruction itself, in double: the float products of
    // the coder leave about 1e-6 of |f|^2 of rounding in |f|^2 - explained.
    std::vector<double> residual(terms_.size());
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t i = 0; i < mine_.size(); ++i)
      errors.run(i, [&] {
        const Index v = mine_[i];
        Eigen::VectorXd r = f_.row(v).transpose().cast<double>();
        for (const SliceTerm& t : terms_[v]) r -= bases_[t.cluster].cast<double>() * t.coefficients;
        residual[v] = r.squaredNorm();
      });
    errors.rethrow();
    share_vertices(
        group_, f_.rows(), [&](Index v, ByteWriter& w) { w.put(residual[std::size_t(v)]); },
        [&](Index v, ByteReader& r) { residual[std::size_t(v)] = r.get<double>(); });
    for (const double r : residual) out.residual2 += r;
    for (const std::vector<SliceTerm>& terms : terms_)
      for (const SliceTerm& t : terms) multiply_adds_ += std::uint64_t(f_.cols()) * std::uint64_t(t.coefficients.size());
    out.multiply_adds = multiply_adds_;
    return out;
  }

 private:
  // What vertex v needs from cluster c: f_v minus its terms from other clusters (their
  // coefficients are in the kept bases).
  Eigen::VectorXd target(const std::vector<SliceTerm>& terms, Index v, int c) const {
    Eigen::VectorXd t = f_.row(v).transpose().cast<double>();
    for (const SliceTerm& term : terms)
      if (term.cluster != c && !bases_.empty()) t -= bases_[term.cluster].cast<double>() * term.coefficients;
    return t;
  }

  // `refine`: start from the kept bases (refined_basis) rather than fit anew.
  std::vector<Eigen::MatrixXf> fit(const std::vector<std::vector<SliceTerm>>& assignment, bool refine) const {
    std::vector<std::vector<Index>> members(clusters_);
    for (Index v = 0; v < static_cast<Index>(assignment.size()); ++v)
      for (const SliceTerm& t : assignment[v]) members[t.cluster].push_back(v);
    std::vector<Eigen::MatrixXf> bases(clusters_);
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic)
    for (int c = 0; c < clusters_; ++c)
      errors.run(std::size_t(c), [&] {
        if (!owns(group_, c)) return;  // another process fits it
        if (members[c].empty()) {  // unused: keeps its basis, or a zero one before the first fit
          bases[c] = bases_.empty() ? Eigen::MatrixXf::Zero(f_.cols(), 1) : bases_[c];
          return;
        }
        Eigen::MatrixXf targets(static_cast<Index>(members[c].size()), f_.cols());
        for (std::size_t i = 0; i < members[c].size(); ++i)
          targets.row(static_cast<Index>(i)) =
              target(assignment[members[c][i]], members[c][i], c).transpose().cast<float>();
        // A kept basis with fewer or zero columns (few or alike members) is fitted anew: it
        // could not grow into what new members bring.
        const bool full = !bases_.empty() && bases_[c].cols() == Index(o_.rank) &&
                          (bases_[c].colwise().squaredNorm().array() > 0.5f).all();
        bases[c] = refine && full ? refined_basis(targets, bases_[c]) : principal_basis(targets, o_.rank);
        const std::uint64_t n = std::uint64_t(targets.rows()), d = std::uint64_t(targets.cols()),
                            q = std::uint64_t(bases[c].cols());
        multiply_adds_ += refine && full ? 2 * n * d * q : n < d ? n * n * d + d * n * q : d * d * n;
      });
    errors.rethrow();
    share_clusters(
        group_, clusters_, [&](Index c, ByteWriter& w) { w.put_matrix(bases[std::size_t(c)]); },
        [&](Index c, ByteReader& r) { bases[std::size_t(c)] = r.get_matrix<Eigen::MatrixXf>(); });
    return bases;
  }

  // Every vertex's best single cluster, then up to k - 1 more terms greedily.
  std::vector<std::vector<SliceTerm>> code(const std::vector<Eigen::MatrixXf>& bases, int k,
                                           std::vector<double>& residual) const {
    std::vector<Index> start = {0};
    for (const Eigen::MatrixXf& b : bases) start.push_back(start.back() + b.cols());
    Eigen::MatrixXf all(f_.cols(), start.back());
    for (int c = 0; c < clusters_; ++c) all.middleCols(start[c], bases[c].cols()) = bases[c];
    const Eigen::MatrixXf projections = blocked_product(f_, all, &group_);
    const Eigen::MatrixXf products = k > 1 ? basis_products(all, start, group_) : Eigen::MatrixXf();
    const std::uint64_t width = std::uint64_t(all.cols()), d = std::uint64_t(all.rows());
    multiply_adds_ += std::uint64_t(mine_.size()) * d * width + (k > 1 ? width * d * width / group_.count() : 0);
    const Index n = f_.rows();
    std::vector<std::vector<SliceTerm>> terms(static_cast<std::size_t>(n));
    residual.assign(static_cast<std::size_t>(n), 0.0);
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t i = 0; i < mine_.size(); ++i)
      errors.run(i, [&] {
        const Index v = mine_[i];
        int best = 0;
        double explained = -1;
        for (int c = 0; c < clusters_; ++c) {
          const double e = projections.row(v).segment(start[c], bases[c].cols()).cast<double>().squaredNorm();
          if (e > explained) explained = e, best = c;
        }
        terms[v] = {{best, projections.row(v).segment(start[best], bases[best].cols()).transpose().cast<double>()}};
        if (k > 1) explained = add_terms(v, projections, products, start, k, terms[v]);
        residual[v] = std::max(0.0, norms2_[v] - explained);
      });
    errors.rethrow();
    share_vertices(
        group_, n,
        [&](Index v, ByteWriter& w) {
          w.put(residual[std::size_t(v)]);
          w.put(std::uint32_t(terms[std::size_t(v)].size()));
          for (const SliceTerm& t : terms[std::size_t(v)]) {
            w.put(std::int32_t(t.cluster));
            w.put(std::uint32_t(t.coefficients.size()));
            w.put(t.coefficients.data(), std::size_t(t.coefficients.size()));
          }
        },
        [&](Index v, ByteReader& r) {
          residual[std::size_t(v)] = r.get<double>();
          terms[std::size_t(v)].resize(r.get<std::uint32_t>());
          for (SliceTerm& t : terms[std::size_t(v)]) {
            t.cluster = r.get<std::int32_t>();
            t.coefficients.resize(r.get<std::uint32_t>());
            r.get(t.coefficients.data(), std::size_t(t.coefficients.size()));
          }
        });
    return terms;
  }

  // Greedy further terms for vertex v: the cluster explaining most of what is left, then a
  // joint least-squares solve over every chosen basis (they are not orthogonal to each
  // other). A term that removes less than float storage resolves is not taken. All of it
  // in coefficients: with P = A^T f (A every basis side by side: the projections) and
  // G = A^T A, what basis c explains of f - sum_t B_t a_t is |P_c - sum_t G_ct a_t|^2 and
  // the joint solve's normal equations are blocks of G and P, so no step touches the
  // features (at the level-2 bunny's 24576 features and 162 clusters, 10^4 times less work).
  double add_terms(Index v, const Eigen::MatrixXf& projections, const Eigen::MatrixXf& products,
                   const std::vector<Index>& start, int k, std::vector<SliceTerm>& terms) const {
    const auto width = [&](int c) { return start[std::size_t(c) + 1] - start[std::size_t(c)]; };
    const Eigen::VectorXd p = projections.row(v).transpose().cast<double>();
    double explained = terms[0].coefficients.squaredNorm();  // an orthonormal basis explains |B^T f|^2
    for (int step = 1; step < k; ++step) {
      Eigen::VectorXd left = p;  // A^T (f - the terms so far)
      for (const SliceTerm& t : terms)
        left -= products.middleCols(start[std::size_t(t.cluster)], width(t.cluster)).cast<double>() * t.coefficients;
      int best = -1;
      double best_gain = 0;
      for (int c = 0; c < clusters_; ++c) {
        if (std::any_of(terms.begin(), terms.end(), [c](const SliceTerm& t) { return t.cluster == c; })) continue;
        const double gain = left.segment(start[std::size_t(c)], width(c)).squaredNorm();
        if (gain > best_gain) best_gain = gain, best = c;
      }
      if (best < 0 || best_gain <= 1e-8 * norms2_[v]) break;
      std::vector<SliceTerm> trial = terms;
      trial.push_back({best, {}});
      std::vector<Index> at = {0};
      for (const SliceTerm& t : trial) at.push_back(at.back() + width(t.cluster));
      Eigen::MatrixXd gram(at.back(), at.back());
      Eigen::VectorXd rhs(at.back());
      for (std::size_t i = 0; i < trial.size(); ++i) {
        const Index ci = start[std::size_t(trial[i].cluster)];
        rhs.segment(at[i], width(trial[i].cluster)) = p.segment(ci, width(trial[i].cluster));
        for (std::size_t j = 0; j < trial.size(); ++j)
          gram.block(at[i], at[j], width(trial[i].cluster), width(trial[j].cluster)) =
              products.block(ci, start[std::size_t(trial[j].cluster)], width(trial[i].cluster), width(trial[j].cluster))
                  .cast<double>();
      }
      gram.diagonal().array() += 1e-12 * std::max(1e-300, gram.diagonal().maxCoeff());  // overlapping bases
      const Eigen::VectorXd a = gram.ldlt().solve(rhs);
      const double next_explained = 2 * a.dot(rhs) - a.dot(gram * a);  // |f|^2 - |f - J a|^2
      if (!(next_explained - explained > 1e-8 * norms2_[v])) break;
      for (std::size_t i = 0; i < trial.size(); ++i) trial[i].coefficients = a.segment(at[i], width(trial[i].cluster));
      terms = std::move(trial);
      explained = next_explained;
    }
    return explained;
  }

  // A cluster no vertex chose takes the worst-coded vertex of a cluster that keeps others.
  void reseed_empty(std::vector<std::vector<SliceTerm>>& terms, const std::vector<double>& residual,
                    const std::vector<Eigen::MatrixXf>& bases) const {
    std::vector<int> users(clusters_, 0);
    for (const auto& t : terms) ++users[t.front().cluster];
    for (int c = 0; c < clusters_; ++c) {
      if (users[c] > 0) continue;
      Index worst = -1;
      for (Index v = 0; v < static_cast<Index>(terms.size()); ++v)
        if (users[terms[v].front().cluster] > 1 && terms[v].size() == 1 && (worst < 0 || residual[v] > residual[worst]))
          worst = v;
      if (worst < 0) return;
      --users[terms[worst].front().cluster];
      terms[worst] = {{c, Eigen::VectorXd::Zero(bases[c].cols())}};
      users[c] = 1;
    }
  }

  const FeatureMatrix& f_;
  const VertexClusterOptions& o_;
  ProcessGroup& group_;
  std::vector<Index> mine_;  // the vertices this process codes
  Eigen::VectorXd norms2_;
  int clusters_ = 0;
  std::vector<Eigen::MatrixXf> bases_;
  std::vector<std::vector<SliceTerm>> terms_;       // the kept coding by bases_
  std::vector<std::vector<SliceTerm>> assignment_;  // what the next fit starts from
  double error2_ = std::numeric_limits<double>::infinity();
  int iterations_ = 0;
  std::size_t candidates_ = 0;
  mutable std::atomic<std::uint64_t> multiply_adds_{0};  // counted in the const fit and code too
};

}  // namespace

ClusteredTucker clustered_model(const VertexClusters& vc, std::size_t rows, const Eigen::MatrixXf& lobe_basis,
                                TensorMethod method) {
  const std::size_t rank = static_cast<std::size_t>(lobe_basis.cols());
  std::vector<TuckerModel> models;
  for (const Eigen::MatrixXf& b : vc.bases) {
    TuckerModel m;
    const std::size_t q = static_cast<std::size_t>(b.cols());
    m.core = Tensor({rows, rank, q});
    for (std::size_t i = 0; i < rows * rank; ++i)
      for (std::size_t j = 0; j < q; ++j) m.core[i * q + j] = b(static_cast<Index>(i), static_cast<Index>(j));
    m.factors = {Eigen::MatrixXd::Identity(static_cast<Index>(rows), static_cast<Index>(rows)),
                 lobe_basis.cast<double>(), Eigen::MatrixXd()};
    models.push_back(std::move(m));
  }
  return assemble_model(method, {rows, static_cast<std::size_t>(lobe_basis.rows()), vc.terms.size()}, 2, models,
                        vc.terms);
}

double VertexClusters::relative_error() const { return norm2 > 0 ? std::sqrt(residual2 / norm2) : 0; }

VertexClusters cluster_vertices(const FeatureMatrix& features, const VertexClusterOptions& o, VertexClusters* cta) {
  const Index n = features.rows();
  if (o.clusters < 1 || o.clusters > n)
    throw Error(fmt::format("--clusters {}: expected 1..{} (the vertices)", o.clusters, n));
  if (o.k < 1 || o.k > o.clusters) throw Error(fmt::format("--k {}: expected 1..{} (the clusters)", o.k, o.clusters));
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  Alternation alternation(features, o);
  Progress progress(fmt::format("{} of {} vertices, {} clusters", o.k > 1 ? "K-CTA" : "CTA", n, o.clusters),
                    static_cast<std::size_t>(o.max_iterations) * (o.k > 1 ? 2 : 1));
  // CTA first; K-CTA continues from its clusters, accepting only improvements, for at most
  // as many rounds as CTA took: a round of either costs about the same (the coding's product
  // of every feature with every basis), so K-CTA costs at most about twice CTA (its later
  // rounds gain little: on the small bunny rounds 4 to 21 took its error 0.2174 -> 0.2087).
  const int cta_rounds = alternation.run_phase(1, o.max_iterations, progress);
  if (o.k > 1 && cta) {
    *cta = alternation.finish();
    cta->seconds = seconds();
  }
  if (o.k > 1) alternation.run_phase(o.k, cta_rounds, progress);
  progress.finish();
  VertexClusters out = alternation.finish();
  out.seconds = seconds();
  return out;
}

}  // namespace brt
