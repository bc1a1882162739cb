#include "core/meso/light_basis.h"

#include <algorithm>
#include <cmath>

namespace brt {
namespace {

// Directions closer to the horizon than this (|cos theta| below it, 2.9 degrees) make a
// set that reaches the horizon: it is interpolated whole.
constexpr double kHorizonBand = 0.05;

}  // namespace

LightBasis::LightBasis(const MaterialAsset& material) : btf_(material.btf.model) {
  const std::vector<Vec3>& lights = material.lights;
  lights_ = lights.size();
  bool above = !lights.empty(), below = false, near_horizon = false;
  for (const Vec3& l : lights) {
    above = above && l.y > 1e-6;
    below = below || l.y < 0;
    near_horizon = near_horizon || std::fabs(l.y) < kHorizonBand;
  }
  fade_ = above || (below && !near_horizon);
  if (below && !near_horizon) {  // two sides, each its own set above the horizon
    for (const bool upper : {true, false}) {
      std::vector<Vec3> mirrored;
      std::vector<std::uint32_t> index;
      for (std::uint32_t i = 0; i < lights.size(); ++i)
        if ((lights[i].y > 0) == upper) {
          mirrored.push_back({lights[i].x, std::fabs(lights[i].y), lights[i].z});
          index.push_back(i);
        }
      sides_.emplace_back(mirrored);
      sides_.back().index = std::move(index);
    }
  } else {
    sides_.emplace_back(lights);
    for (std::uint32_t i = 0; i < lights.size(); ++i) sides_.back().index.push_back(i);
  }
  for (Side& side : sides_)
    for (const std::uint32_t i : side.index) side.heights.push_back(std::fabs(lights[i].y));
  for (const TuckerCluster& c : btf_.clusters) {
    offset_.push_back(size_);
    size_ += c.factors[0].cols;
  }
}

LightBasis::Lookup LightBasis::lookup(Vec3 light) const {
  const bool lower = sides_.size() == 2 && light.y < 0;
  const Side& side = sides_[lower ? 1 : 0];
  const Vec3 seen = lower ? Vec3{light.x, -light.y, light.z} : light;
  const DirectionWeights w = side.lights.weights(seen);
  // Beyond the side's boundary: its value times the cosine ratio (see the header).
  double fade = 1;
  if (fade_) {
    double height = 0;
    for (int k = 0; k < 3; ++k) height += w.weight[k] * side.heights[w.index[k]];
    fade = height > 0 ? std::min(1.0, std::max(0.0, seen.y) / height) : 0.0;
  }
  Lookup out;
  for (int k = 0; k < 3; ++k) {
    out.index[k] = side.index[w.index[k]];
    out.weight[k] = w.weight[k] > 0 ? fade * w.weight[k] : 0.0;
  }
  return out;
}

void LightBasis::evaluate(Vec3 light, float* out, const std::vector<char>* clusters) const {
  const Lookup l = lookup(light);
  for (std::size_t c = 0; c < btf_.clusters.size(); ++c) {
    if (clusters && !(*clusters)[c]) continue;
    const Factor& u = btf_.clusters[c].factors[0];
    float* row = out + offset_[c];
    for (std::size_t i = 0; i < u.cols; ++i) {
      double sum = 0;
      for (int k = 0; k < 3; ++k)
        if (l.weight[k] > 0) sum += l.weight[k] * u.row(l.index[k])[i];
      row[i] = static_cast<float>(sum);
    }
  }
}

void LightBasis::tabulated(std::size_t j, float* out) const {
  for (std::size_t c = 0; c < btf_.clusters.size(); ++c) {
    const Factor& u = btf_.clusters[c].factors[0];
    for (std::size_t i = 0; i < u.cols; ++i) out[offset_[c] + i] = u.row(j)[i];
  }
}

}  // namespace brt
