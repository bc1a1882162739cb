#pragma once
// A material's VOTF as a field: the signed distance (texels, positive covered) from the
// meso-structure's silhouette seen from a view at tile coordinates (s, t), views and
// texels interpolated, and the occlusion rule and coverage built on it (Fig. 9.6).
// Tabulated for every (view, texel) when that takes at most the table limit (the VOTF
// lookups in the occlusion filter were a quarter of the direct transfer's time without).
#include <cstddef>

#include "core/asset/material_asset.h"
#include "core/meso/direction_interpolation.h"
#include "core/meso/texel_grid.h"

namespace brt {

class VotfField {
 public:
  VotfField(const MaterialAsset& material, std::size_t table_limit_bytes);
  bool exists() const { return m_.votf.has_value(); }
  std::size_t table_bytes() const { return table_.size() * sizeof(float); }
  // +infinity (always covers) for a material without a VOTF.
  double signed_distance(const DirectionWeights& view, double s, double t) const;
  // The fraction of a `footprint`-texel-wide box around (s, t) that the structure covers,
  // the boundary taken as straight across it: 1/2 + distance / footprint in [0, 1]; the
  // 0/1 rule for no footprint.
  double coverage(const DirectionWeights& view, double s, double t, double footprint) const;

 private:
  double reconstructed_distance(const DirectionWeights& view, const Texels& texels) const;

  const MaterialAsset& m_;
  Tensor table_;  // (view, x, y), or empty: reconstructed per lookup
};

}  // namespace brt
