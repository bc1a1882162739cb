#include "core/meso/light_weight_table.h"

#include <algorithm>
#include <cmath>

#include "core/math/bfloat16.h"
#include "core/util/parallel.h"

namespace brt {
namespace {

// a . b over n floats in eight running sums (a fixed order, so the same result every call,
// and one the compiler can vectorise, which a single running sum would forbid it).
float dot(const float* a, const float* b, std::size_t n) {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int j = 0; j < 8; ++j) acc[j] += a[i + j] * b[i + j];
  float sum = 0;
  for (; i < n; ++i) sum += a[i] * b[i];
  for (float x : acc) sum += x;
  return sum;
}

// acc[i % 8] += a[i] (w[0] c[0][i] + w[1] c[1][i] + w[2] c[2][i]) over n floats: a row dotted
// with incident light interpolated over a triangle's corners, without storing the
// interpolated light, into eight running sums the caller reduces once for all its rows (a
// fixed order, so the same result every call, and one the compiler vectorises).
void add_interpolated_dot(const float* a, const float* const c[3], const float w[3], std::size_t n, float acc[8]) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int j = 0; j < 8; ++j) acc[j] += a[i + j] * (w[0] * c[0][i + j] + w[1] * c[1][i + j] + w[2] * c[2][i + j]);
  for (int j = 0; i < n; ++i, ++j) acc[j] += a[i] * (w[0] * c[0][i] + w[1] * c[1][i] + w[2] * c[2][i]);
}

float reduced(const float acc[8]) {
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

// rows[i] = (or +=, when `add`) sum_c w[c] row[c][i] over a bilinear lookup's four texels:
// one pass that writes each blended weight once, instead of clearing and adding four times.
// Added one texel at a time onto the row as it was, as those four passes added them, so the
// sums are the same to the last bit (a texel the lookup does not use adds w = 0).
void blend_texels(const std::uint16_t* const row[4], const float w[4], std::size_t n, bool add, float* rows) {
  for (std::size_t i = 0; i < n; ++i) {
    float sum = add ? rows[i] : 0.0f;
    for (int c = 0; c < 4; ++c) sum += w[c] * from_bfloat16(row[c][i]);
    rows[i] = sum;
  }
}

}  // namespace

LightWeightTable::LightWeightTable(const MaterialAsset& material, const LightBasis& basis,
                                   std::size_t table_limit_bytes)
    : m_(material), basis_(basis) {
  const std::size_t texels = std::size_t(m_.width) * std::size_t(m_.height);
  // The basis rows a view's weights can use: its clusters' (all of them when the model is
  // not clustered along the views); the table holds only those.
  const ClusteredTucker& btf = m_.btf.model;
  view_rows_.resize(m_.views.size());
  std::size_t table_floats = 0;
  for (std::size_t v = 0; v < m_.views.size(); ++v) {
    if (btf.mode != 1) {
      view_rows_[v] = {{0, basis_.size()}};
    } else {
      for (std::uint32_t t = btf.term_begin[v]; t < btf.term_begin[v + 1]; ++t) {
        const std::uint32_t c = btf.term_cluster[t];
        view_rows_[v].push_back({basis_.offset(c), basis_.offset(c) + btf.clusters[c].factors[0].cols});
      }
    }
    std::size_t used = 0;
    for (const auto& [begin, end] : view_rows_[v]) used += end - begin;
    std::uint32_t same = 0;  // the first view with these rows (neighbouring views mostly share them)
    while (view_rows_[same] != view_rows_[v]) ++same;
    row_set_.push_back(same == v ? std::uint32_t(v) : row_set_[same]);
    view_used_.push_back(used);
    view_start_.push_back(table_floats);
    table_floats += texels * 3 * used;
  }
  if (table_floats * sizeof(float) <= table_limit_bytes) {
    tabulate(table_floats);
    build_shade_levels();
    grey_ = channels_equal();
  }
}

std::size_t LightWeightTable::table_bytes() const {
  std::size_t bytes = table_.size() * sizeof(float);
  for (const ShadeLevel& level : shade_levels_) bytes += level.table.size() * sizeof(std::uint16_t);
  return bytes;
}

bool LightWeightTable::channels_equal() const {
  float largest = 0;
  for (float v : table_) largest = std::max(largest, std::abs(v));
  const float tolerance = 1e-4f * largest;
  const std::size_t texels = std::size_t(m_.width) * std::size_t(m_.height);
  for (std::size_t view = 0; view < m_.views.size(); ++view) {
    const std::size_t used = view_used_[view];
    for (std::size_t t = 0; t < texels; ++t) {
      const float* row = &table_[view_start_[view] + t * 3 * used];
      for (std::size_t k = 0; k < used; ++k)
        if (std::abs(row[k] - row[used + k]) > tolerance || std::abs(row[k] - row[2 * used + k]) > tolerance)
          return false;
    }
  }
  return true;
}

// The light weights of every view and texel at once: the BTF model with each cluster's
// light factor replaced by its block of the identity (basis rows at the cluster's offset)
// reconstructs, slice by slice along the views, exactly the weights, with the engine's
// mode-by-mode expansion instead of a full core contraction per texel.
void LightWeightTable::tabulate(std::size_t floats) {
  ClusteredTucker weights_model = m_.btf.model;
  weights_model.shape[0] = basis_.size();
  for (std::size_t c = 0; c < weights_model.clusters.size(); ++c) {
    Factor& u = weights_model.clusters[c].factors[0];
    const std::size_t rank = u.cols;
    u.rows = basis_.size();
    u.values.assign(basis_.size() * rank, 0.0f);
    for (std::size_t r = 0; r < rank; ++r) u.values[(basis_.offset(c) + r) * rank + r] = 1.0f;
  }
  std::vector<float> table(floats);
  const std::size_t w = std::size_t(m_.width), h = std::size_t(m_.height);
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic)
  for (std::size_t view = 0; view < m_.views.size(); ++view)
    errors.run(view, [&] {
      const Tensor slice = reconstruct_slice(weights_model, view);  // (basis, x, y, ch)
      const std::size_t used = view_used_[view];
      for (std::size_t y = 0; y < h; ++y)
        for (std::size_t x = 0; x < w; ++x) {
          float* row = &table[view_start_[view] + (y * w + x) * 3 * used];
          for (std::size_t ch = 0; ch < 3; ++ch) {
            std::size_t j = ch * used;
            for (const auto& [begin, end] : view_rows_[view])
              for (std::size_t k = begin; k < end; ++k) row[j++] = slice[((k * w + x) * h + y) * 3 + ch];
          }
        }
    });
  errors.rethrow();
  table_ = std::move(table);
}

void LightWeightTable::build_shade_levels() {
  auto store = [this](int width, int height, const std::vector<float>& table) {
    ShadeLevel level{width, height, std::vector<std::uint16_t>(table.size())};
    for (std::size_t i = 0; i < table.size(); ++i) level.table[i] = to_bfloat16(table[i]);
    shade_levels_.push_back(std::move(level));
  };
  int w = m_.width, h = m_.height;
  store(w, h, table_);
  std::vector<float> finer_level;  // the float level the next one averages (table_ first)
  const float* finer = table_.data();
  for (int level = 1; w % 2 == 0 && h % 2 == 0; ++level) {
    const int nw = w / 2, nh = h / 2;
    std::vector<float> next(table_.size() >> (2 * level));
    for (std::size_t view = 0; view < m_.views.size(); ++view) {
      const std::size_t n = 3 * view_used_[view];
      const float* src = finer + (view_start_[view] >> (2 * (level - 1)));
      float* dst = next.data() + (view_start_[view] >> (2 * level));
      for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x) {
          const float* a = src + (std::size_t(2 * y) * w + 2 * x) * n;
          const float* b = a + std::size_t(w) * n;  // the row below
          float* out = dst + (std::size_t(y) * nw + x) * n;
          for (std::size_t i = 0; i < n; ++i) out[i] = 0.25f * (a[i] + a[n + i] + b[i] + b[n + i]);
        }
    }
    store(nw, nh, next);
    finer_level = std::move(next);
    finer = finer_level.data();
    w = nw, h = nh;
  }
}

void LightWeightTable::add_texel_weights(std::size_t view, std::size_t x, std::size_t y, double w, double* sum) const {
  if (!table_.empty()) {
    const std::size_t used = view_used_[view];
    const float* row = &table_[view_start_[view] + (y * std::size_t(m_.width) + x) * 3 * used];
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (const auto& [begin, end] : view_rows_[view]) {
        double* out = sum + ch * basis_.size() + begin;
        for (std::size_t k = 0; k < end - begin; ++k) out[k] += w * row[k];
        row += end - begin;
      }
    return;
  }
  // Without a table (a material over the table limit) a lookup contracts the model: its
  // scratch is allocated here, a small cost beside that.
  std::vector<double> scratch(reconstruction_scratch_size(m_.btf.model));
  for (std::size_t ch = 0; ch < 3; ++ch) {
    const std::size_t index[5] = {0, view, x, y, ch};
    for_each_open_term(m_.btf.model, index, 0, scratch.data(), [&](std::uint32_t cluster, const double* values) {
      double* out = &sum[ch * basis_.size() + basis_.offset(cluster)];
      for (std::size_t r = 0; r < m_.btf.model.clusters[cluster].factors[0].cols; ++r) out[r] += w * values[r];
    });
  }
}

void LightWeightTable::light_weights(const DirectionWeights& wv, double s, double t, float* weights,
                                     EvaluationScratch& scratch) const {
  const Texels k = bilinear_texels(s, t, m_.width, m_.height);
  std::vector<double>& sum = scratch.sum;
  sum.assign(3 * basis_.size(), 0.0);
  for (int v = 0; v < 3; ++v)
    for (int c = 0; c < 4; ++c)
      if (wv.weight[v] > 0 && k.w[c] > 0)
        add_texel_weights(wv.index[v], k.x[c], k.y[c], wv.weight[v] * k.w[c], sum.data());
  for (std::size_t i = 0; i < sum.size(); ++i) weights[i] = static_cast<float>(sum[i]);
}

Rgb LightWeightTable::btf(const float* basis, const DirectionWeights& wv, double s, double t,
                          EvaluationScratch& scratch) const {
  double rgb[3] = {0, 0, 0};
  if (table_.empty()) {  // contracted lookups: every row
    std::vector<float>& weights = scratch.weights;
    weights.resize(3 * basis_.size());
    light_weights(wv, s, t, weights.data(), scratch);
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (std::size_t k = 0; k < basis_.size(); ++k) rgb[ch] += double(basis[k]) * weights[ch * basis_.size() + k];
    return {rgb[0], rgb[1], rgb[2]};
  }
  const Texels k = bilinear_texels(s, t, m_.width, m_.height);
  for (int v = 0; v < 3; ++v)
    for (int c = 0; c < 4; ++c) {
      const double w = wv.weight[v] * k.w[c];
      if (!(w > 0)) continue;
      const std::size_t view = wv.index[v];
      const float* row = &table_[view_start_[view] + (k.y[c] * std::size_t(m_.width) + k.x[c]) * 3 * view_used_[view]];
      for (std::size_t ch = 0; ch < 3; ++ch) {
        double dot = 0;
        for (const auto& [begin, end] : view_rows_[view]) {
          for (std::size_t j = 0; j < end - begin; ++j) dot += double(basis[begin + j]) * row[j];
          row += end - begin;
        }
        rgb[ch] += w * dot;
      }
    }
  return {rgb[0], rgb[1], rgb[2]};
}

Rgb LightWeightTable::shaded_btf(Vec3 light, EvaluationScratch& scratch) const {
  scratch.clusters.assign(basis_.cluster_count(), 0);
  for (int g = 0; g < scratch.groups; ++g)
    for (const auto& [begin, end] : view_rows_[scratch.group_view[g]])
      for (std::size_t c = 0; c < basis_.cluster_count(); ++c)
        if (basis_.offset(c) >= begin && basis_.offset(c) < end) scratch.clusters[c] = 1;
  scratch.basis.resize(basis_.size());
  basis_.evaluate(light, scratch.basis.data(), &scratch.clusters);
  const float* basis = scratch.basis.data();
  double rgb[3] = {0, 0, 0};
  for (int g = 0; g < scratch.groups; ++g) {
    const float* row = scratch.group_rows[g].data();
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (const auto& [begin, end] : view_rows_[scratch.group_view[g]]) {
        rgb[ch] += dot(row, basis + begin, end - begin);
        row += end - begin;
      }
  }
  return {rgb[0], rgb[1], rgb[2]};
}

Rgb LightWeightTable::shade(const DirectionWeights& wv, double s, double t, const float* const corners[3],
                            const double corner_weights[3], double footprint, EvaluationScratch& scratch) const {
  const float cw[3] = {static_cast<float>(corner_weights[0]), static_cast<float>(corner_weights[1]),
                       static_cast<float>(corner_weights[2])};
  scratch.groups = 0;
  if (table_.empty()) {  // contracted lookups: every row
    double sum[3] = {0, 0, 0};
    std::vector<float>& weights = scratch.weights;
    weights.resize(3 * basis_.size());
    light_weights(wv, s, t, weights.data(), scratch);
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (std::size_t i = ch * basis_.size(); i < (ch + 1) * basis_.size(); ++i)
        sum[ch] += weights[i] * (cw[0] * corners[0][i] + cw[1] * corners[1][i] + cw[2] * corners[2][i]);
    return {sum[0], sum[1], sum[2]};
  }
  // View samples with the same rows (the same clusters: neighbouring views mostly are) blend
  // their texels' rows into one group first (element-wise: vectorised), so the incident
  // light is interpolated and dotted once per group instead of once per view sample.
  std::size_t group_view[3];
  int group_of[3];
  const int groups = view_groups(wv, group_view, group_of);
  const ShadeRows where(*this, s, t, footprint);
  std::vector<float>* const group_rows = scratch.group_rows;
  bool started[3] = {false, false, false};
  for (int v = 0; v < 3; ++v) {
    const int g = group_of[v];
    if (g < 0) continue;
    const std::size_t view_sample = wv.index[v], used = view_used_[view_sample];
    if (group_rows[g].size() < 3 * used) group_rows[g].resize(3 * used);  // grows once
    const std::uint16_t* const rows[4] = {where.row(*this, view_sample, 0), where.row(*this, view_sample, 1),
                                          where.row(*this, view_sample, 2), where.row(*this, view_sample, 3)};
    float w[4];  // 0 for a texel the bilinear lookup does not use
    for (int c = 0; c < 4; ++c)
      w[c] = where.texels.w[c] > 0 ? static_cast<float>(wv.weight[v] * where.texels.w[c]) : 0.0f;
    blend_texels(rows, w, 3 * used, started[g], group_rows[g].data());
    started[g] = true;
  }
  scratch.groups = groups;
  std::copy_n(group_view, groups, scratch.group_view);
  float acc[3][8] = {};
  for (int g = 0; g < groups; ++g) {
    const float* row = group_rows[g].data();
    for (std::size_t ch = 0; ch < 3; ++ch)
      for (const auto& [begin, end] : view_rows_[group_view[g]]) {
        const std::size_t first = ch * basis_.size() + begin;
        const float* const c[3] = {corners[0] + first, corners[1] + first, corners[2] + first};
        add_interpolated_dot(row, c, cw, end - begin, acc[ch]);
        row += end - begin;
      }
  }
  return {reduced(acc[0]), reduced(acc[1]), reduced(acc[2])};
}

int LightWeightTable::view_groups(const DirectionWeights& wv, std::size_t group_view[3], int group_of[3]) const {
  int groups = 0;
  for (int v = 0; v < 3; ++v) {
    group_of[v] = -1;
    if (!(wv.weight[v] > 0)) continue;
    int g = 0;
    while (g < groups && row_set_[group_view[g]] != row_set_[wv.index[v]]) ++g;
    if (g == groups) group_view[groups++] = wv.index[v];
    group_of[v] = g;
  }
  return groups;
}

// The mip level whose texels are nearest the footprint in scale (log2 rounded: measured at
// level 2 of the bunny against the ground truth 0.0759, rounding down 0.0765): level L for
// footprints in [2^(L - 1/2), 2^(L + 1/2)), without a log2 per hit.
LightWeightTable::ShadeRows::ShadeRows(const LightWeightTable& e, double s, double t, double footprint) {
  for (double edge = std::sqrt(2.0); level + 1 < e.shade_levels_.size() && footprint >= edge; edge *= 2) ++level;
  const ShadeLevel& tables = e.shade_levels_[level];
  table = tables.table.data();
  width = tables.width;
  texels = bilinear_texels(s, t, tables.width, tables.height);
}

}  // namespace brt
