#pragma once
// The view side of a material's factored BTF: for a view and tile coordinates, the weights
// of the light basis (core/meso/light_basis.h) per channel, B(light, view, s, t, ch) =
// sum_k basis(light)[k] * weights[ch * basis size + k]. Tabulated for every (view, texel)
// when that takes at most the table limit (a lookup is then 12 table rows instead of 36
// core contractions: the bounce transfer was 10x slower without it), with a mipmap of it in
// bfloat16 for shading; contracted from the model per lookup otherwise.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/asset/material_asset.h"
#include "core/math/vec3.h"
#include "core/meso/direction_interpolation.h"
#include "core/meso/light_basis.h"
#include "core/meso/texel_grid.h"

namespace brt {

// What a lookup works in, owned by its caller (one per thread): no allocation per lookup,
// and none of it hidden in the library.
struct EvaluationScratch {
  std::vector<double> sum;
  std::vector<float> basis, weights, group_rows[3];
  std::vector<char> clusters;  // shaded_btf: the clusters whose light basis rows it reads
  // What the last shade() blended: `groups` view-sample groups (0: none, shade contracted
  // the model), group g's rows in group_rows[g] for the rows of view sample group_view[g].
  int groups = 0;
  std::size_t group_view[3] = {0, 0, 0};
};

class LightWeightTable {
 public:
  LightWeightTable(const MaterialAsset& material, const LightBasis& basis, std::size_t table_limit_bytes);
  std::size_t table_bytes() const;
  // Every light weight the same in the three channels (to 1e-4 of the largest); false
  // without a table.
  bool grey() const { return grey_; }
  std::size_t mip_levels() const { return std::max<std::size_t>(1, shade_levels_.size()); }
  // `weights` gets 3 * basis size: views interpolated, texels bilinear.
  void light_weights(const DirectionWeights& view, double s, double t, float* weights,
                     EvaluationScratch& scratch) const;
  // B(light, view, s, t) for the light basis at a light (LightBasis::evaluate): the weights
  // dotted with it, reading only the rows of the view samples' clusters (a sharp light's
  // BTF per hit: no array of every row to clear, fill and dot).
  Rgb btf(const float* basis, const DirectionWeights& view, double s, double t, EvaluationScratch& scratch) const;
  // B(light, ...) from the weights the last shade() on `scratch` blended (its view, texels
  // and mip level): a sharp light at a hit the transfer just shaded costs the light basis of
  // the clusters read and a dot product. Only when scratch.groups > 0.
  Rgb shaded_btf(Vec3 light, EvaluationScratch& scratch) const;
  // The weights dotted with incident light per basis row interpolated over a triangle's
  // corners (MaterialEvaluator::shade), reading only the rows of the view samples' clusters.
  Rgb shade(const DirectionWeights& view, double s, double t, const float* const corners[3],
            const double corner_weights[3], double footprint, EvaluationScratch& scratch) const;

 private:
  // sum[ch * basis + k] += w * (the BTF at view sample `view` and texel (x, y), contracted
  // over everything but the light mode).
  void add_texel_weights(std::size_t view, std::size_t x, std::size_t y, double w, double* sum) const;
  // The view samples of `view` grouped by their rows: group_view[g] a view sample of group
  // g, group_of[v] the group of view sample slot v (-1 for an unused slot); the group count.
  int view_groups(const DirectionWeights& view, std::size_t group_view[3], int group_of[3]) const;
  void tabulate(std::size_t floats);
  void build_shade_levels();
  bool channels_equal() const;

  const MaterialAsset& m_;
  const LightBasis& basis_;
  // Per view sample, the ranges of basis rows its clusters own: the weights are zero
  // elsewhere, so the table holds only those (an eighth of a row for 8 clusters: 8x less
  // memory, and a lookup reads a few cache lines instead of 36).
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> view_rows_;
  std::vector<std::size_t> view_used_, view_start_;  // rows used; the view's first float in table_
  std::vector<std::uint32_t> row_set_;  // per view, the first view sample with the same rows
  // view_start_[view] + ((y * width + x) * 3 + ch) * view_used_[view] + j: the j-th used row
  std::vector<float> table_;
  bool grey_ = false;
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
    ShadeRows(const LightWeightTable& e, double s, double t, double footprint);
    const std::uint16_t* row(const LightWeightTable& e, std::size_t view_sample, int texel) const {
      return table + (e.view_start_[view_sample] >> (2 * level)) +
             (texels.y[texel] * std::size_t(width) + texels.x[texel]) * 3 * e.view_used_[view_sample];
    }
    std::size_t level = 0;
    const std::uint16_t* table = nullptr;
    int width = 0;
    Texels texels;
  };
};

}  // namespace brt
