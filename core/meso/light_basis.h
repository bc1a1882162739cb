#pragma once
// The light side of a material's factored BTF: for each cluster c of its view clustering,
// the rows of its light factor U^c_l interpolated at a light direction (tile frame).
// Cluster c's R_c values start at offset(c); size() in all.
#include <cstddef>
#include <vector>

#include "core/asset/material_asset.h"
#include "core/meso/direction_interpolation.h"

namespace brt {

class LightBasis {
 public:
  explicit LightBasis(const MaterialAsset& material);
  std::size_t size() const { return size_; }
  std::size_t offset(std::size_t cluster) const { return offset_[cluster]; }
  void evaluate(Vec3 light, float* out) const;

 private:
  const ClusteredTucker& btf_;
  DirectionInterpolator lights_;
  std::vector<std::size_t> offset_;
  std::size_t size_ = 0;
};

}  // namespace brt
