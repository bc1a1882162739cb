#include "core/meso/light_basis.h"

namespace brt {

LightBasis::LightBasis(const MaterialAsset& material) : btf_(material.btf.model), lights_(material.lights) {
  for (const TuckerCluster& c : btf_.clusters) {
    offset_.push_back(size_);
    size_ += c.factors[0].cols;
  }
}

void LightBasis::evaluate(Vec3 light, float* out) const {
  const DirectionWeights w = lights_.weights(light);
  for (std::size_t c = 0; c < btf_.clusters.size(); ++c) {
    const Factor& u = btf_.clusters[c].factors[0];
    float* row = out + offset_[c];
    for (std::size_t i = 0; i < u.cols; ++i) {
      double sum = 0;
      for (int k = 0; k < 3; ++k)
        if (w.weight[k] > 0) sum += w.weight[k] * u.row(w.index[k])[i];
      row[i] = static_cast<float>(sum);
    }
  }
}

}  // namespace brt
