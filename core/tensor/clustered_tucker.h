#pragma once
// The one model behind N-SVD, CTA and K-CTA: Tucker models clustered along one mode.
// Slice s of that mode is a sum of terms; a term of cluster c with coefficients a is
//   core_c  x_mode a^T  x_m U_c^(m)  for every other mode m,
// so N-SVD is one cluster whose slice coefficients are the rows of its mode factor, CTA
// gives every slice one term, and K-CTA up to K. Evaluating an element or a fibre needs no
// allocation: pass a scratch buffer of reconstruction_scratch_size() doubles.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/tensor/tensor.h"

namespace brt {

// A row-major float matrix: a Tucker factor with one row per index of its mode.
struct Factor {
  std::size_t rows = 0, cols = 0;
  std::vector<float> values;
  const float* row(std::size_t i) const { return values.data() + i * cols; }
};

struct TuckerCluster {
  Tensor core;                  // ranks R_0 x ... x R_{N-1}; R_mode = length of its coefficients
  std::vector<Factor> factors;  // one per mode; the clustered mode's is empty
};

enum class TensorMethod { Nsvd, Cta, Kcta };
const char* method_name(TensorMethod method);

struct ClusteredTucker {
  TensorMethod method = TensorMethod::Nsvd;
  std::vector<std::size_t> shape;
  int mode = 0;  // the clustered mode
  std::vector<TuckerCluster> clusters;
  // The terms of slice s are term_begin[s] .. term_begin[s + 1] - 1; term t belongs to
  // cluster term_cluster[t] and its coefficients start at coefficients[term_offset[t]].
  std::vector<std::uint32_t> term_begin;
  std::vector<std::uint32_t> term_cluster;
  std::vector<std::uint32_t> term_offset;
  std::vector<float> coefficients;

  std::size_t slices() const { return shape[mode]; }
};

// Throws brt::Error, naming `source` and the inconsistent field, unless every size and
// index agrees with the shape (run on everything read from a file).
void check_model(const ClusteredTucker& model, const std::string& source);

std::size_t reconstruction_scratch_size(const ClusteredTucker& model);

// x[index] (index has one entry per mode).
float reconstruct_element(const ClusteredTucker& model, const std::size_t* index, double* scratch);

// The fibre along `fibre_mode` through `index` (its entry for fibre_mode is ignored):
// shape[fibre_mode] values into out.
void reconstruct_fibre(const ClusteredTucker& model, const std::size_t* index, int fibre_mode, float* out,
                       double* scratch);

// The terms of slice index[mode], each contracted over every mode but `open_mode` (not the
// clustered mode): f(cluster, w) receives the term's cluster and the core_shape[open_mode]
// values w, so that the element at index with open_mode set to i is
// sum over terms of w . factor_{open_mode}.row(i). What a BTF's light basis multiplies.
template <typename F>
void for_each_open_term(const ClusteredTucker& model, const std::size_t* index, int open_mode, double* scratch, F f);

// Slice s of the clustered mode (a tensor of the other modes, in order).
Tensor reconstruct_slice(const ClusteredTucker& model, std::size_t s);

Tensor reconstruct(const ClusteredTucker& model);

// Multiply-adds of the most expensive element evaluation: the run-time cost bound.
std::size_t element_multiply_adds(const ClusteredTucker& model);

// Bytes of the model's numbers (cores, factors, coefficients, term tables).
std::size_t model_bytes(const ClusteredTucker& model);

namespace tucker_detail {
// The term's core contracted over every mode but `keep` (-1: all modes), in scratch.
const double* contract_term(const ClusteredTucker& model, std::uint32_t t, const std::size_t* index, int keep,
                            double* scratch);
}  // namespace tucker_detail

template <typename F>
void for_each_open_term(const ClusteredTucker& model, const std::size_t* index, int open_mode, double* scratch, F f) {
  const std::size_t s = index[model.mode];
  for (std::uint32_t t = model.term_begin[s]; t < model.term_begin[s + 1]; ++t)
    f(model.term_cluster[t], tucker_detail::contract_term(model, t, index, open_mode, scratch));
}

}  // namespace brt
