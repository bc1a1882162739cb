#include "core/meso/material_evaluation.h"

#include <cmath>
#include <limits>

namespace brt {
namespace {

// Reconstruction scratch without an allocation per lookup (lookups run inside Embree
// filters, once per candidate hit): one growing buffer per thread.
double* scratch_buffer(std::size_t size) {
  thread_local std::vector<double> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

}  // namespace

MaterialEvaluator::MaterialEvaluator(const MaterialAsset& material, std::size_t table_limit_bytes)
    : m_(material), lights_(material.lights), views_(material.views) {
  for (const TuckerCluster& c : m_.btf.model.clusters) {
    basis_offset_.push_back(basis_size_);
    basis_size_ += c.factors[0].cols;
  }
  scratch_btf_ = reconstruction_scratch_size(m_.btf.model);
  if (m_.votf) scratch_votf_ = reconstruction_scratch_size(m_.votf->model);
  const std::size_t row = 3 * basis_size_, texels = std::size_t(m_.width) * std::size_t(m_.height),
                    entries = m_.views.size() * texels * row;
  if (entries * sizeof(float) > table_limit_bytes) return;
  std::vector<float> table(entries);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t e = 0; e < m_.views.size() * texels; ++e) {
    std::vector<double> sum(row, 0.0);
    add_texel_weights(e / texels, e % std::size_t(m_.width), (e % texels) / std::size_t(m_.width), 1.0, sum.data());
    for (std::size_t i = 0; i < row; ++i) table[e * row + i] = static_cast<float>(sum[i]);
  }
  table_ = std::move(table);
}

void MaterialEvaluator::add_texel_weights(std::size_t view, std::size_t x, std::size_t y, double w, double* sum) const {
  if (!table_.empty()) {
    const float* row = &table_[((view * std::size_t(m_.height) + y) * std::size_t(m_.width) + x) * 3 * basis_size_];
    for (std::size_t i = 0; i < 3 * basis_size_; ++i) sum[i] += w * row[i];
    return;
  }
  double* scratch = scratch_buffer(scratch_btf_);
  for (std::size_t ch = 0; ch < 3; ++ch) {
    const std::size_t index[5] = {0, view, x, y, ch};
    for_each_open_term(m_.btf.model, index, 0, scratch, [&](std::uint32_t cluster, const double* values) {
      double* out = &sum[ch * basis_size_ + basis_offset_[cluster]];
      for (std::size_t r = 0; r < m_.btf.model.clusters[cluster].factors[0].cols; ++r) out[r] += w * values[r];
    });
  }
}

void MaterialEvaluator::light_basis(Vec3 light, float* out) const {
  const DirectionWeights w = lights_.weights(light);
  for (std::size_t c = 0; c < m_.btf.model.clusters.size(); ++c) {
    const Factor& u = m_.btf.model.clusters[c].factors[0];
    float* row = out + basis_offset_[c];
    for (std::size_t i = 0; i < u.cols; ++i) {
      double sum = 0;
      for (int k = 0; k < 3; ++k)
        if (w.weight[k] > 0) sum += w.weight[k] * u.row(w.index[k])[i];
      row[i] = static_cast<float>(sum);
    }
  }
}

void MaterialEvaluator::light_weights(Vec3 view, double s, double t, float* weights) const {
  const DirectionWeights wv = views_.weights(view);
  const Texels k = texels(s, t);
  thread_local std::vector<double> sum;  // per hit in the bounce transfer: no allocation
  sum.assign(3 * basis_size_, 0.0);
  for (int v = 0; v < 3; ++v)
    for (int c = 0; c < 4; ++c)
      if (wv.weight[v] > 0 && k.w[c] > 0)
        add_texel_weights(wv.index[v], k.x[c], k.y[c], wv.weight[v] * k.w[c], sum.data());
  for (std::size_t i = 0; i < sum.size(); ++i) weights[i] = static_cast<float>(sum[i]);
}

MaterialEvaluator::Texels MaterialEvaluator::texels(double s, double t) const {
  const double x = (s - std::floor(s)) * m_.width - 0.5, y = (t - std::floor(t)) * m_.height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
  auto wrap = [](double i, int n) { return static_cast<std::size_t>(((static_cast<long long>(i) % n) + n) % n); };
  Texels k;
  for (int c = 0; c < 4; ++c) {
    k.x[c] = wrap(x0 + (c & 1), m_.width);
    k.y[c] = wrap(y0 + (c >> 1), m_.height);
    k.w[c] = (c & 1 ? fx : 1 - fx) * (c >> 1 ? fy : 1 - fy);
  }
  return k;
}

double MaterialEvaluator::signed_distance(Vec3 view, double s, double t) const {
  if (!m_.votf) return std::numeric_limits<double>::infinity();
  const DirectionWeights w = views_.weights(view);
  const Texels k = texels(s, t);
  double* scratch = scratch_buffer(scratch_votf_);
  double sum = 0;
  for (int v = 0; v < 3; ++v) {
    if (!(w.weight[v] > 0)) continue;
    for (int c = 0; c < 4; ++c) {
      if (!(k.w[c] > 0)) continue;
      const std::size_t index[3] = {w.index[v], k.x[c], k.y[c]};
      sum += w.weight[v] * k.w[c] * reconstruct_element(m_.votf->model, index, scratch);
    }
  }
  return sum;
}

Rgb MaterialEvaluator::btf(Vec3 light, Vec3 view, double s, double t) const {
  const DirectionWeights wl = lights_.weights(light), wv = views_.weights(view);
  const Texels k = texels(s, t);
  double* scratch = scratch_buffer(scratch_btf_);
  double rgb[3] = {0, 0, 0};
  for (int l = 0; l < 3; ++l) {
    if (!(wl.weight[l] > 0)) continue;
    for (int v = 0; v < 3; ++v) {
      if (!(wv.weight[v] > 0)) continue;
      for (int c = 0; c < 4; ++c) {
        if (!(k.w[c] > 0)) continue;
        const double w = wl.weight[l] * wv.weight[v] * k.w[c];
        float fibre[3];
        const std::size_t index[5] = {wl.index[l], wv.index[v], k.x[c], k.y[c], 0};
        reconstruct_fibre(m_.btf.model, index, 4, fibre, scratch);
        for (int ch = 0; ch < 3; ++ch) rgb[ch] += w * fibre[ch];
      }
    }
  }
  return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace brt
