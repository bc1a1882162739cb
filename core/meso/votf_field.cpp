#include "core/meso/votf_field.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/meso/texel_grid.h"

namespace brt {

VotfField::VotfField(const MaterialAsset& material, std::size_t table_limit_bytes) : m_(material) {
  const std::size_t texels = std::size_t(m_.width) * std::size_t(m_.height);
  if (m_.votf && m_.views.size() * texels * sizeof(float) <= table_limit_bytes) table_ = reconstruct(m_.votf->model);
}

double VotfField::coverage(const DirectionWeights& view, double s, double t, double footprint) const {
  const double d = signed_distance(view, s, t);
  if (!(footprint > 0)) return d > 0 ? 1 : 0;
  return std::clamp(0.5 + d / footprint, 0.0, 1.0);  // +infinity (no VOTF): 1
}

double VotfField::signed_distance(const DirectionWeights& w, double s, double t) const {
  if (!m_.votf) return std::numeric_limits<double>::infinity();
  const Texels k = bilinear_texels(s, t, m_.width, m_.height);
  const std::size_t width = std::size_t(m_.width), height = std::size_t(m_.height);
  if (table_.size() == 0) return reconstructed_distance(w, k);
  // Every hit of every ray asks (the occlusion filter): the texels' offsets within a view's
  // plane once, not per view, and no scratch.
  std::size_t texel[4];
  for (int c = 0; c < 4; ++c) texel[c] = k.x[c] * height + k.y[c];
  double sum = 0;
  for (int v = 0; v < 3; ++v) {
    if (!(w.weight[v] > 0)) continue;
    const float* plane = table_.data() + w.index[v] * width * height;
    for (int c = 0; c < 4; ++c)
      if (k.w[c] > 0) sum += w.weight[v] * k.w[c] * plane[texel[c]];
  }
  return sum;
}

// Without a table (a VOTF over the table limit) a lookup reconstructs up to 12 elements:
// its scratch is allocated here, a small cost beside those.
double VotfField::reconstructed_distance(const DirectionWeights& w, const Texels& k) const {
  std::vector<double> scratch(reconstruction_scratch_size(m_.votf->model));
  double sum = 0;
  for (int v = 0; v < 3; ++v) {
    if (!(w.weight[v] > 0)) continue;
    for (int c = 0; c < 4; ++c) {
      if (!(k.w[c] > 0)) continue;
      const std::size_t index[3] = {w.index[v], k.x[c], k.y[c]};
      sum += w.weight[v] * k.w[c] * reconstruct_element(m_.votf->model, index, scratch.data());
    }
  }
  return sum;
}

}  // namespace brt
