#include "core/tensor/clustered_tucker.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/util/error.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

// out[a * inner + b] = sum_r in[(a * rank + r) * inner + b] * v[r]: contracts one mode of a
// (outer, rank, inner) array with a vector.
template <typename In, typename V>
void contract(const In* in, std::size_t outer, std::size_t rank, std::size_t inner, const V* v, double* out) {
  for (std::size_t a = 0; a < outer; ++a)
    for (std::size_t b = 0; b < inner; ++b) {
      double sum = 0;
      for (std::size_t r = 0; r < rank; ++r) sum += double(in[(a * rank + r) * inner + b]) * v[r];
      out[a * inner + b] = sum;
    }
}

}  // namespace

namespace tucker_detail {

// Contracts the core of one term with a vector for every mode except `keep` (none when
// keep < 0), last mode first. Returns the result (R_keep values, or one) inside scratch.
const double* contract_term(const ClusteredTucker& model, std::uint32_t t, const std::size_t* index, int keep,
                            double* scratch) {
  const TuckerCluster& cluster = model.clusters[model.term_cluster[t]];
  const std::vector<std::size_t>& ranks = cluster.core.shape();
  const int order = static_cast<int>(ranks.size());
  const std::size_t half = cluster.core.size();
  double* buffers[2] = {scratch, scratch + half};
  const float* first = cluster.core.data();
  const double* current = nullptr;
  std::size_t outer = cluster.core.size(), inner = 1;
  int next = 0;
  for (int m = order - 1; m >= 0; --m) {
    outer /= ranks[m];
    if (m == keep) {
      inner *= ranks[m];
      continue;
    }
    const float* coefficients =
        m == model.mode ? model.coefficients.data() + model.term_offset[t] : cluster.factors[m].row(index[m]);
    if (current == nullptr)
      contract(first, outer, ranks[m], inner, coefficients, buffers[next]);
    else
      contract(current, outer, ranks[m], inner, coefficients, buffers[next]);
    current = buffers[next];
    next ^= 1;
  }
  if (current == nullptr) {  // order-1 tensor whose only mode is kept: copy the core
    for (std::size_t i = 0; i < cluster.core.size(); ++i) buffers[0][i] = cluster.core[i];
    current = buffers[0];
  }
  return current;
}

}  // namespace tucker_detail

namespace {

using tucker_detail::contract_term;

// y[a, i, b] = sum_r u(i, r) x[a, r, b] for x of shape (outer, rank, inner): one factor
// applied to one mode of a dense array.
std::vector<double> apply_factor(const std::vector<double>& x, std::size_t outer, std::size_t rank, std::size_t inner,
                                 const Factor& u) {
  std::vector<double> y(outer * u.rows * inner, 0.0);
  for (std::size_t a = 0; a < outer; ++a)
    for (std::size_t i = 0; i < u.rows; ++i) {
      double* out = y.data() + (a * u.rows + i) * inner;
      for (std::size_t r = 0; r < rank; ++r) {
        const double w = u.row(i)[r];
        const double* in = x.data() + (a * rank + r) * inner;
        for (std::size_t b = 0; b < inner; ++b) out[b] += w * in[b];
      }
    }
  return y;
}

// One term over its whole slice: the core contracted with the term's coefficients along the
// clustered mode, then expanded mode by mode by the factors (sequential mode products: a
// few multiply-adds per output element and rank, instead of a full core contraction per
// fibre).
std::vector<double> expand_term(const ClusteredTucker& model, std::uint32_t t) {
  const TuckerCluster& cluster = model.clusters[model.term_cluster[t]];
  std::vector<std::size_t> dims = cluster.core.shape();  // becomes the slice's shape
  const int order = static_cast<int>(dims.size());
  std::size_t outer = 1, inner = 1;
  for (int m = 0; m < model.mode; ++m) outer *= dims[m];
  for (int m = model.mode + 1; m < order; ++m) inner *= dims[m];
  std::vector<double> x(outer * inner);
  contract(cluster.core.data(), outer, dims[model.mode], inner, model.coefficients.data() + model.term_offset[t],
           x.data());
  dims[model.mode] = 1;
  for (int m = 0; m < order; ++m) {
    if (m == model.mode) continue;
    std::size_t before = 1, after = 1;
    for (int k = 0; k < m; ++k) before *= dims[k];
    for (int k = m + 1; k < order; ++k) after *= dims[k];
    x = apply_factor(x, before, dims[m], after, cluster.factors[m]);
    dims[m] = cluster.factors[m].rows;
  }
  return x;
}

std::size_t term_cost(const TuckerCluster& cluster) {
  std::size_t cost = 0, size = cluster.core.size();
  for (int m = cluster.core.order() - 1; m >= 0; --m) {
    cost += size;
    size /= cluster.core.dim(m);
  }
  return cost;
}

}  // namespace

const char* method_name(TensorMethod method) {
  switch (method) {
    case TensorMethod::Nsvd:
      return "nsvd";
    case TensorMethod::Cta:
      return "cta";
    case TensorMethod::Kcta:
      return "kcta";
  }
  return "?";
}

void check_model(const ClusteredTucker& model, const std::string& source) {
  const auto fail = [&](const std::string& what) { throw Error(source + ": tensor model: " + what); };
  const int order = static_cast<int>(model.shape.size());
  if (order < 1 || order > kMaxTensorOrder) fail(fmt::format("shape has order {}, expected 1..5", order));
  if (model.mode < 0 || model.mode >= order) fail(fmt::format("cluster_mode {} outside 0..{}", model.mode, order - 1));
  for (std::size_t c = 0; c < model.clusters.size(); ++c) {
    const TuckerCluster& cluster = model.clusters[c];
    if (cluster.core.order() != order)
      fail(fmt::format("clusters[{}].core has order {}, expected {}", c, cluster.core.order(), order));
    if (cluster.factors.size() != static_cast<std::size_t>(order))
      fail(fmt::format("clusters[{}].factors: expected {}", c, order));
    for (int m = 0; m < order; ++m) {
      if (m == model.mode) continue;
      const Factor& f = cluster.factors[m];
      if (f.rows != model.shape[m] || f.cols != cluster.core.dim(m) || f.values.size() != f.rows * f.cols)
        fail(fmt::format("clusters[{}].factors[{}] is {}x{}, expected {}x{}", c, m, f.rows, f.cols, model.shape[m],
                         cluster.core.dim(m)));
    }
  }
  const std::size_t slices = model.shape[model.mode];
  if (model.term_begin.size() != slices + 1 || model.term_begin.front() != 0)
    fail(fmt::format("term_begin has {} entries, expected {} starting at 0", model.term_begin.size(), slices + 1));
  const std::size_t terms = model.term_begin.back();
  if (model.term_cluster.size() != terms || model.term_offset.size() != terms)
    fail(fmt::format("{} terms but {} clusters and {} offsets", terms, model.term_cluster.size(),
                     model.term_offset.size()));
  for (std::size_t s = 0; s < slices; ++s)
    if (model.term_begin[s + 1] < model.term_begin[s]) fail(fmt::format("term_begin[{}] decreases", s + 1));
  for (std::size_t t = 0; t < terms; ++t) {
    if (model.term_cluster[t] >= model.clusters.size())
      fail(fmt::format("term_cluster[{}] = {}, only {} clusters", t, model.term_cluster[t], model.clusters.size()));
    const std::size_t length = model.clusters[model.term_cluster[t]].core.dim(model.mode);
    if (std::size_t(model.term_offset[t]) + length > model.coefficients.size())
      fail(fmt::format("term_offset[{}] runs past the {} coefficients", t, model.coefficients.size()));
  }
}

std::size_t reconstruction_scratch_size(const ClusteredTucker& model) {
  std::size_t largest = 1;
  for (const TuckerCluster& c : model.clusters) largest = std::max(largest, c.core.size());
  return 2 * largest;
}

float reconstruct_element(const ClusteredTucker& model, const std::size_t* index, double* scratch) {
  double sum = 0;
  const std::size_t s = index[model.mode];
  for (std::uint32_t t = model.term_begin[s]; t < model.term_begin[s + 1]; ++t)
    sum += *contract_term(model, t, index, -1, scratch);
  return static_cast<float>(sum);
}

void reconstruct_fibre(const ClusteredTucker& model, const std::size_t* index, int fibre_mode, float* out,
                       double* scratch) {
  const std::size_t length = model.shape[fibre_mode];
  if (fibre_mode == model.mode) {  // across slices: every element has its own terms
    std::size_t at[kMaxTensorOrder];
    std::copy(index, index + model.shape.size(), at);
    for (std::size_t i = 0; i < length; ++i) {
      at[fibre_mode] = i;
      out[i] = reconstruct_element(model, at, scratch);
    }
    return;
  }
  std::fill(out, out + length, 0.0f);
  const std::size_t s = index[model.mode];
  for (std::uint32_t t = model.term_begin[s]; t < model.term_begin[s + 1]; ++t) {
    const double* w = contract_term(model, t, index, fibre_mode, scratch);
    const Factor& factor = model.clusters[model.term_cluster[t]].factors[fibre_mode];
    for (std::size_t i = 0; i < length; ++i) {
      double sum = 0;
      for (std::size_t r = 0; r < factor.cols; ++r) sum += double(factor.row(i)[r]) * w[r];
      out[i] += static_cast<float>(sum);
    }
  }
}

Tensor reconstruct_slice(const ClusteredTucker& model, std::size_t s) {
  std::vector<std::size_t> shape;
  for (std::size_t m = 0; m < model.shape.size(); ++m)
    if (static_cast<int>(m) != model.mode) shape.push_back(model.shape[m]);
  if (shape.empty()) shape.push_back(1);
  Tensor slice(shape);
  std::vector<double> sum(slice.size(), 0.0);
  for (std::uint32_t t = model.term_begin[s]; t < model.term_begin[s + 1]; ++t) {
    const std::vector<double> term = expand_term(model, t);
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += term[i];
  }
  for (std::size_t i = 0; i < sum.size(); ++i) slice[i] = static_cast<float>(sum[i]);
  return slice;
}

Tensor reconstruct(const ClusteredTucker& model) {
  Tensor full(model.shape);
  const std::size_t outer = full.outer(model.mode), inner = full.inner(model.mode), slices = model.slices();
  WorkerErrors errors;
#pragma omp parallel for schedule( \
    dynamic) if (worth_parallel(full.size() * (model.clusters.empty() ? 1 : model.clusters.front().core.size())))
  for (std::size_t s = 0; s < slices; ++s)
    errors.run(s, [&] {
      const Tensor slice = reconstruct_slice(model, s);
      for (std::size_t o = 0; o < outer; ++o)
        std::copy_n(slice.data() + o * inner, inner, full.data() + (o * slices + s) * inner);
    });
  errors.rethrow();
  return full;
}

std::size_t element_multiply_adds(const ClusteredTucker& model) {
  std::size_t worst = 0;
  for (std::size_t s = 0; s < model.slices(); ++s) {
    std::size_t cost = 0;
    for (std::uint32_t t = model.term_begin[s]; t < model.term_begin[s + 1]; ++t)
      cost += term_cost(model.clusters[model.term_cluster[t]]);
    worst = std::max(worst, cost);
  }
  return worst;
}

std::size_t model_bytes(const ClusteredTucker& model) {
  std::size_t floats = model.coefficients.size();
  for (const TuckerCluster& c : model.clusters) {
    floats += c.core.size();
    for (const Factor& f : c.factors) floats += f.values.size();
  }
  return 4 * floats + 4 * (model.term_begin.size() + model.term_cluster.size() + model.term_offset.size());
}

}  // namespace brt
