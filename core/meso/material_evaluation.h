#pragma once
// A material asset evaluated between its samples (docs/design.md, "Bi-scale radiance
// transfer"): directions in the tile frame interpolate the tabulated light and view
// directions (core/meso/direction_interpolation.h), tile coordinates interpolate texels
// bilinearly with periodic wrap (texel (i, j) centred at ((i + 0.5)/W, (j + 0.5)/H),
// core/meso/tile_coordinates.h). The transfer precompute, the path tracer's bi-scale mode
// and the plugin evaluate materials only through this class, a facade over the light basis
// (core/meso/light_basis.h), the light-weight table (core/meso/light_weight_table.h) and
// the VOTF field (core/meso/votf_field.h). Lookups work in a caller's EvaluationScratch
// (one per thread).
#include <cstdint>

#include "core/asset/material_asset.h"
#include "core/meso/direction_interpolation.h"
#include "core/meso/light_basis.h"
#include "core/meso/light_weight_table.h"
#include "core/meso/votf_field.h"

namespace brt {

class MaterialEvaluator {
 public:
  // The light-weight and VOTF tables are built when each takes at most `table_limit_bytes`.
  explicit MaterialEvaluator(const MaterialAsset& material, std::size_t table_limit_bytes = std::size_t(256) << 20);
  // Not copyable or movable: its parts refer to one another and to the material.
  MaterialEvaluator(const MaterialEvaluator&) = delete;
  MaterialEvaluator& operator=(const MaterialEvaluator&) = delete;
  // The tables' memory: light weights (float, and bfloat16 levels for shade) and VOTF distances.
  std::size_t table_bytes() const { return weights_.table_bytes() + votf_.table_bytes(); }

  // The light basis of the compressed BTF (LightBasis): cluster c's R_c values start at
  // light_basis_offset(c); light_basis_size() in all.
  std::size_t light_basis_size() const { return basis_.size(); }
  std::size_t light_basis_offset(std::size_t cluster) const { return basis_.offset(cluster); }
  void light_basis(Vec3 light, float* out) const { basis_.evaluate(light, out); }
  const LightBasis& light_basis() const { return basis_; }

  // The other side of the factored BTF: B(light, view, s, t, ch) =
  // sum_k light_basis(light)[k] * weights[ch * light_basis_size() + k], for a view and tile
  // coordinates (views interpolated, texels bilinear). `weights` gets 3 * light_basis_size().
  void light_weights(Vec3 view, double s, double t, float* weights, EvaluationScratch& scratch) const {
    weights_.light_weights(view_weights(view), s, t, weights, scratch);
  }
  void light_weights(const DirectionWeights& view, double s, double t, float* weights,
                     EvaluationScratch& scratch) const {
    weights_.light_weights(view, s, t, weights, scratch);
  }
  // BRT's shading of a hit (spec §9.2.2, step 5): per channel, the light weights at (view,
  // s, t) dotted with incident light per basis row, the incident light interpolated over a
  // triangle's three corners (`corners[j]`: 3 * light_basis_size() values, layout as the
  // weights; `corner_weights` the barycentrics). Only the rows of the clusters of the (up to
  // 3) view samples around `view` are read, since the weights are zero elsewhere, and no
  // weights are written out: a few dozen rows per pixel instead of every cluster's.
  // `footprint`: the pixel's width in texels; from sqrt 2 on the weights come from the
  // level of a mipmap of the table (level L averages 2^L x 2^L texels) whose texel is
  // nearest the pixel (log2 rounded), so the texture is filtered rather than aliased (and
  // read from a table that fits in cache); below, and without a table, the texels
  // themselves. With a table the weights are read in bfloat16: each weight within 2^-9 of
  // light_weights()' (relative), so the result is within 2^-9 sum |weight x incident|.
  Rgb shade(Vec3 view, double s, double t, const float* const corners[3], const double corner_weights[3],
            double footprint, EvaluationScratch& scratch) const {
    return weights_.shade(view_weights(view), s, t, corners, corner_weights, footprint, scratch);
  }
  // The same for a view already located among the view samples (a hit's occlusion test
  // located it: the lookup is not repeated for its shading).
  Rgb shade(const DirectionWeights& view, double s, double t, const float* const corners[3],
            const double corner_weights[3], double footprint, EvaluationScratch& scratch) const {
    return weights_.shade(view, s, t, corners, corner_weights, footprint, scratch);
  }
  DirectionWeights view_weights(Vec3 view) const { return views_.weights(view); }
  bool has_votf() const { return votf_.exists(); }
  // Every light weight the same in the three channels (to 1e-4 of the largest): a grey
  // material, whose light needs one channel, not three. Decided from the weights table;
  // a material too large for one is taken as coloured.
  bool grey() const { return weights_.grey(); }
  // With the texels themselves (1 without a table).
  std::size_t mip_levels() const { return weights_.mip_levels(); }
  // The VOTF's signed distance (texels, positive covered) seen from `view` at tile
  // coordinates (s, t); a material without a VOTF returns +infinity (always covers).
  double signed_distance(Vec3 view, double s, double t) const { return signed_distance(view_weights(view), s, t); }
  double signed_distance(const DirectionWeights& view, double s, double t) const {
    return votf_.signed_distance(view, s, t);
  }
  // The occlusion rule's test (Fig. 9.6): does the meso-structure stop a ray that leaves
  // or enters the surface at (s, t) towards `view`? Pure: the same answer every call.
  bool covered(Vec3 view, double s, double t) const { return signed_distance(view, s, t) > 0; }
  // Visibility anti-aliasing: the fraction of a pixel's footprint, `footprint` texels wide
  // and centred at (s, t), that the meso-structure covers seen from `view`, taking the
  // boundary as straight across a box footprint: 1/2 + signed distance / footprint,
  // clamped to [0, 1]. 1 or 0 wherever the footprint does not reach the boundary (the
  // occlusion rule's answer), and the 0/1 rule itself as the footprint shrinks to 0.
  double coverage(Vec3 view, double s, double t, double footprint) const {
    return coverage(view_weights(view), s, t, footprint);
  }
  double coverage(const DirectionWeights& view, double s, double t, double footprint) const {
    return votf_.coverage(view, s, t, footprint);
  }
  int texels_across() const { return m_.width; }  // per tile, along s

  // The material has light directions below the surface (an open structure lit through
  // from behind, bonn162): light from below reaches what is seen from above.
  bool lit_from_below() const { return lit_from_below_; }
  // The material has view directions below the surface: its underside is tabulated too.
  bool seen_from_below() const { return seen_from_below_; }
  // The BTF (radiance per unit irradiance, RGB) for a light and a view direction at (s, t);
  // or for a view already located (view_weights), as a shading step that has it does.
  Rgb btf(Vec3 light, Vec3 view, double s, double t, EvaluationScratch& scratch) const {
    return located_btf(light, view_weights(view), s, t, scratch);
  }
  Rgb located_btf(Vec3 light, const DirectionWeights& view, double s, double t, EvaluationScratch& scratch) const;
  // After shade(view, s, t, ...) on `scratch`: the BTF for a light from the light weights
  // that shade blended (the same view samples, texels and mip level), or located_btf when
  // it had none to keep (a material without a weight table).
  Rgb shaded_btf(Vec3 light, const DirectionWeights& view, double s, double t, EvaluationScratch& scratch) const;

 private:
  const MaterialAsset& m_;
  DirectionInterpolator views_;
  LightBasis basis_;
  LightWeightTable weights_;
  VotfField votf_;
  bool lit_from_below_ = false, seen_from_below_ = false;
};

}  // namespace brt
