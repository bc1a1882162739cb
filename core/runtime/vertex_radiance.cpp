#include "core/runtime/vertex_radiance.h"

#include <fmt/format.h>

#include "core/sphere/icosphere.h"
#include "core/srbf/gaussian.h"
#include "core/util/error.h"

namespace brt {

VertexRadiance::VertexRadiance(const TransferAsset& transfer, std::size_t object)
    : object_(transfer.objects.at(object)),
      centres_(icosphere_directions(transfer.srbf_level)),
      bandwidth_(transfer.srbf_bandwidth) {
  const ClusteredTucker& m = object_.model.model;
  rows_ = 3 * std::size_t(object_.light_basis_size);
  vertices_ = object_.vertex_count;
  if (m.shape.size() != 3 || m.mode != 2 || m.shape[0] != rows_ || m.shape[1] != centres_.size() ||
      m.shape[2] != vertices_)
    throw Error(fmt::format("transfer object '{}': model: expected shape ({}, {}, {}) clustered along the vertices",
                            object_.name, rows_, centres_.size(), vertices_));
  radiance_.assign(rows_ * vertices_, 0.0f);
  // brt-compress gives every cluster of an object the object's lobe basis: W^T A l is then
  // one product per frame, not one per cluster.
  shared_lobe_factor_ = true;
  for (const TuckerCluster& c : m.clusters)
    shared_lobe_factor_ = shared_lobe_factor_ && c.factors[1].values == m.clusters.front().factors[1].values;
}

// W^T (A l) per channel: the lit lobe vector in a lobe factor's columns (3 x its columns).
std::vector<double> VertexRadiance::lit_lobes(const Factor& lobe, const std::vector<double>& lit) {
  std::vector<double> y(3 * lobe.cols, 0.0);
  for (std::size_t k = 0; k < lobe.rows; ++k) {
    const float* w = lobe.row(k);
    for (int ch = 0; ch < 3; ++ch) {
      const double l = lit[3 * k + ch];
      double* out = &y[ch * lobe.cols];
      for (std::size_t b = 0; b < lobe.cols; ++b) out[b] += l * w[b];
    }
  }
  return y;
}

void VertexRadiance::relight(const LobeSet& lighting) {
  // A l: the lighting's product integral with every transfer lobe, per channel.
  const std::size_t lobes = centres_.size();
  std::vector<double> lit(3 * lobes, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < lobes; ++k) {
    double r = 0, g = 0, b = 0;  // in registers, not through the shared vector
    for (const Lobe& l : lighting) {
      const double p = gaussian_srbf_product_integral(centres_[k], bandwidth_, l.centre, l.bandwidth);
      r += p * l.weight.r;
      g += p * l.weight.g;
      b += p * l.weight.b;
    }
    lit[3 * k] = r;
    lit[3 * k + 1] = g;
    lit[3 * k + 2] = b;
  }
  // Per cluster M_c (rows x vertex rank): the core contracted with W^T A l in its lobe mode,
  // each row with its own channel's lighting, then the row factor.
  const ClusteredTucker& m = object_.model.model;
  const std::size_t per_channel = rows_ / 3;
  std::vector<std::vector<double>> lit_cluster(m.clusters.size());
  const std::vector<double> shared =
      shared_lobe_factor_ ? lit_lobes(m.clusters.front().factors[1], lit) : std::vector<double>();
#pragma omp parallel for schedule(dynamic)
  for (std::size_t c = 0; c < m.clusters.size(); ++c) {
    const TuckerCluster& cl = m.clusters[c];
    const std::size_t r0 = cl.core.shape()[0], r1 = cl.core.shape()[1], r2 = cl.core.shape()[2];
    const Factor& rows = cl.factors[0];
    const std::vector<double> y = shared_lobe_factor_ ? shared : lit_lobes(cl.factors[1], lit);
    std::vector<double> z(3 * r0 * r2, 0.0);
    for (std::size_t a = 0; a < r0; ++a)
      for (std::size_t b = 0; b < r1; ++b) {
        const float* core = cl.core.data() + (a * r1 + b) * r2;
        for (int ch = 0; ch < 3; ++ch) {  // the vertex rank innermost: contiguous in both
          double* out = &z[(ch * r0 + a) * r2];
          const double yb = y[ch * r1 + b];
          for (std::size_t j = 0; j < r2; ++j) out[j] += yb * core[j];
        }
      }
    std::vector<double>& out = lit_cluster[c];
    out.assign(rows_ * r2, 0.0);
    for (std::size_t row = 0; row < rows_; ++row) {
      const std::size_t ch = row / per_channel;
      for (std::size_t a = 0; a < r0; ++a) {
        const double u = rows.row(row)[a];
        if (u == 0) continue;  // the transfer's row factor is the identity
        for (std::size_t j = 0; j < r2; ++j) out[row * r2 + j] += u * z[(ch * r0 + a) * r2 + j];
      }
    }
  }
  // Per vertex: the sum of its terms.
#pragma omp parallel for schedule(static)
  for (std::size_t v = 0; v < vertices_; ++v) {
    float* r = radiance_.data() + v * rows_;
    thread_local std::vector<double> sum, coefficients;
    sum.assign(rows_, 0.0);
    for (std::uint32_t t = m.term_begin[v]; t < m.term_begin[v + 1]; ++t) {
      const std::vector<double>& mc = lit_cluster[m.term_cluster[t]];
      const std::size_t r2 = mc.size() / rows_;
      coefficients.assign(&m.coefficients[m.term_offset[t]], &m.coefficients[m.term_offset[t]] + r2);
      for (std::size_t row = 0; row < rows_; ++row) {
        const double* lit_row = &mc[row * r2];
        double dot = 0;  // in a register: the sum's store would otherwise be in the loop
        for (std::size_t j = 0; j < r2; ++j) dot += lit_row[j] * coefficients[j];
        sum[row] += dot;
      }
    }
    for (std::size_t row = 0; row < rows_; ++row) r[row] = static_cast<float>(sum[row]);
  }
}

void VertexRadiance::add(const VertexRadiance& other) {
  if (other.rows_ != rows_ || other.vertices_ != vertices_)
    throw Error("the indirect transfer of object '" + object_.name + "' has " + std::to_string(other.vertices_) +
                " vertices x " + std::to_string(other.rows_) + " rows, the transfer " + std::to_string(vertices_) +
                " x " + std::to_string(rows_));
  for (std::size_t i = 0; i < radiance_.size(); ++i) radiance_[i] += other.radiance_[i];
}

}  // namespace brt
