#pragma once
// A material asset evaluated between its samples (docs/design.md, "Bi-scale radiance
// transfer"): directions in the tile frame interpolate the tabulated light and view
// directions (core/meso/direction_interpolation.h), tile coordinates interpolate texels
// bilinearly with periodic wrap (texel (i, j) centred at ((i + 0.5)/W, (j + 0.5)/H),
// core/meso/tile_coordinates.h). The transfer precompute, the path tracer's bi-scale mode
// and the plugin evaluate materials only through this class.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/asset/material_asset.h"
#include "core/meso/direction_interpolation.h"

namespace brt {

class MaterialEvaluator {
 public:
  // Light weights and VOTF distances of every (view, texel) are tabulated when a table
  // takes at most `table_limit_bytes` (a lookup is then 12 table rows instead of 36 core
  // contractions: the bounce transfer was 10x slower without it, and the VOTF lookups in
  // the occlusion filter a quarter of the direct transfer's time).
  explicit MaterialEvaluator(const MaterialAsset& material, std::size_t table_limit_bytes = std::size_t(256) << 20);
  // The tables' memory: light weights (float, for light_weights and btf; bfloat16 levels
  // for shade) and VOTF distances.
  std::size_t table_bytes() const;

  // The light basis of the compressed BTF: for each cluster c of its view clustering, the
  // rows of its light factor U^c_l, interpolated at `light` (tile frame). Layout: cluster
  // c's R_c values start at light_basis_offset(c); light_basis_size() in all.
  std::size_t light_basis_size() const { return basis_size_; }
  std::size_t light_basis_offset(std::size_t cluster) const { return basis_offset_[cluster]; }
  void light_basis(Vec3 light, float* out) const;

  // The other side of the factored BTF: B(light, view, s, t, ch) =
  // sum_k light_basis(light)[k] * weights[ch * light_basis_size() + k], for a view and tile
  // coordinates (views interpolated, texels bilinear). `weights` gets 3 * light_basis_size().
  void light_weights(Vec3 view, double s, double t, float* weights) const {
    light_weights(view_weights(view), s, t, weights);
  }
  void light_weights(const DirectionWeights& view, double s, double t, float* weights) const;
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
            double footprint = 0) const {
    return shade(view_weights(view), s, t, corners, corner_weights, footprint);
  }
  // The same for a view already located among the view samples (a hit's occlusion test
  // located it: the lookup is not repeated for its shading).
  Rgb shade(const DirectionWeights& view, double s, double t, const float* const corners[3],
            const double corner_weights[3], double footprint = 0) const;
  DirectionWeights view_weights(Vec3 view) const { return views_.weights(view); }
  bool has_votf() const { return m_.votf.has_value(); }
  // Every light weight the same in the three channels (to 1e-4 of the largest): a grey
  // material, whose light needs one channel, not three. Decided from the weights table;
  // a material too large for one is taken as coloured.
  bool grey() const { return grey_; }
  // With the texels themselves (1 without a table).
  std::size_t mip_levels() const { return std::max<std::size_t>(1, shade_levels_.size()); }
  // The VOTF's signed distance (texels, positive covered) seen from `view` at tile
  // coordinates (s, t); a material without a VOTF returns +infinity (always covers).
  double signed_distance(Vec3 view, double s, double t) const { return signed_distance(view_weights(view), s, t); }
  double signed_distance(const DirectionWeights& view, double s, double t) const;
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
  double coverage(const DirectionWeights& view, double s, double t, double footprint) const;
  int texels_across() const { return m_.width; }  // per tile, along s

  // The material has light directions below the surface (an open structure lit through
  // from behind, bonn162): light from below reaches what is seen from above.
  bool lit_from_below() const { return lit_from_below_; }
  // The material has view directions below the surface: its underside is tabulated too.
  bool seen_from_below() const { return seen_from_below_; }
  // The BTF (radiance per unit irradiance, RGB) for a light and a view direction at (s, t).
  Rgb btf(Vec3 light, Vec3 view, double s, double t) const;

 private:
  // The four texels around (s, t) and their bilinear weights.
  struct Texels {
    std::size_t x[4], y[4];
    double w[4];
  };
  Texels texels(double s, double t) const { return texels(s, t, m_.width, m_.height); }
  static Texels texels(double s, double t, int width, int height);
  // sum[ch * basis + k] += w * (the BTF at view sample `view` and texel (x, y), contracted
  // over everything but the light mode).
  void add_texel_weights(std::size_t view, std::size_t x, std::size_t y, double w, double* sum) const;
  void tabulate_light_weights(std::size_t floats);
  void build_shade_levels();
  bool channels_equal() const;

  const MaterialAsset& m_;
  DirectionInterpolator lights_, views_;
  std::vector<std::size_t> basis_offset_;
  std::size_t basis_size_ = 0;
  std::size_t scratch_btf_ = 0, scratch_votf_ = 0;
  // Per view sample, the ranges of basis rows its clusters own: the weights are zero
  // elsewhere, so the table holds only those (an eighth of a row for 8 clusters: 8x less
  // memory, and a lookup reads a few cache lines instead of 36).
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> view_rows_;
  std::vector<std::size_t> view_used_, view_start_;  // rows used; the view's first float in table_
  // view_start_[view] + ((y * width + x) * 3 + ch) * view_used_[view] + j: the j-th used row
  std::vector<float> table_;
  bool grey_ = false;
  bool lit_from_below_ = false, seen_from_below_ = false;
  // What shade() reads: table_ and its coarser levels in bfloat16 (shading reads rows
  // scattered over texels and views, bound by memory: half the bytes of float, for a
  // rounding of at most 2^-9 per weight). Level L averages 2^L x 2^L texels of table_ (in
  // float, then rounded), view v's first value at view_start_[v] / 4^L; levels are added
  // while both sides of the texel grid stay even.
  struct ShadeLevel {
    int width = 0, height = 0;
    std::vector<std::uint16_t> table;
  };
  std::vector<ShadeLevel> shade_levels_;
  // Where a shade reads: its level's table, texels, and each view sample's rows there.
  struct ShadeRows {
    ShadeRows(const MaterialEvaluator& e, double s, double t, double footprint);
    const std::uint16_t* row(const MaterialEvaluator& e, std::size_t view_sample, int texel) const {
      return table + (e.view_start_[view_sample] >> (2 * level)) +
             (texels.y[texel] * std::size_t(width) + texels.x[texel]) * 3 * e.view_used_[view_sample];
    }
    void prefetch(const MaterialEvaluator& e, const DirectionWeights& view, const float* const corners[3]) const;
    std::size_t level = 0;
    const std::uint16_t* table = nullptr;
    int width = 0;
    Texels texels;
  };
  Tensor votf_table_;  // (view, x, y)
};

}  // namespace brt
