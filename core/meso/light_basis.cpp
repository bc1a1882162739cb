#include "core/meso/light_basis.h"

#include <algorithm>

namespace brt {

LightBasis::LightBasis(const MaterialAsset& material) : btf_(material.btf.model), lights_(material.lights) {
  above_horizon_ = !material.lights.empty();
  for (const Vec3& l : material.lights) {
    heights_.push_back(l.y);
    above_horizon_ = above_horizon_ && l.y > 1e-6;
  }
  for (const TuckerCluster& c : btf_.clusters) {
    offset_.push_back(size_);
    size_ += c.factors[0].cols;
  }
}

void LightBasis::evaluate(Vec3 light, float* out) const {
  const DirectionWeights w = lights_.weights(light);
  // Beyond the set's boundary: its value times the cosine ratio (see the header).
  double fade = 1;
  if (above_horizon_) {
    double height = 0;
    for (int k = 0; k < 3; ++k) height += w.weight[k] * heights_[w.index[k]];
    fade = height > 0 ? std::min(1.0, std::max(0.0, light.y) / height) : 0.0;
  }
  for (std::size_t c = 0; c < btf_.clusters.size(); ++c) {
    const Factor& u = btf_.clusters[c].factors[0];
    float* row = out + offset_[c];
    for (std::size_t i = 0; i < u.cols; ++i) {
      double sum = 0;
      for (int k = 0; k < 3; ++k)
        if (w.weight[k] > 0) sum += w.weight[k] * u.row(w.index[k])[i];
      row[i] = static_cast<float>(fade * sum);
    }
  }
}

}  // namespace brt
