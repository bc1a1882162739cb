#pragma once
// The light side of a material's factored BTF: for each cluster c of its view clustering,
// the rows of its light factor U^c_l interpolated at a light direction (tile frame).
// Cluster c's R_c values start at offset(c); size() in all.
//
// Light towards the horizon (docs/design.md, "Directions between samples"): a set of
// light directions above the horizon stops at its lowest direction (a ring at 72-75
// degrees for the Bonn layouts); beyond it the interpolation holds the value on the set's
// boundary, which includes the boundary's cosine, so grazing light would be over-counted
// (a flat Lambert tile lit at 89 degrees would reflect as at 75). The basis is therefore
// scaled by min(1, cos theta / sum_k w_k cos theta_k), the interpolation weights w_k of
// the directions used: 1 inside the set (where the weights reproduce the direction, up to
// a chord's shortening), never above 1, falling to 0 at the horizon, and exact for a
// Lambert surface (whose tabulated values are albedo cos theta_k / pi).
//
// A set on both sides of the surface with none of its directions near the horizon (bonn162,
// icosa-both:N) is two such sets: a light above is interpolated among the directions above
// and a light below among those below (mirrored), each with the same rule. Triangulated
// whole, a light at the horizon would blend the lowest ring above with the highest below
// (measured: a closed sponge bunny with holes 15 % too bright at icosa-both:1, whose lowest
// ring is 58 degrees from the normal).
#include <array>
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
  // `clusters`: when given, only the rows of the clusters it marks are written (a shading
  // that reads a few clusters' rows, as a sharp light's).
  void evaluate(Vec3 light, float* out, const std::vector<char>* clusters = nullptr) const;
  std::size_t cluster_count() const { return offset_.size(); }

  // The basis is linear in its values at the material's light directions: evaluate(light)
  // = sum_k weight[k] tabulated(index[k]) (unused slots weigh 0), the interpolation's
  // weights times the horizon fade. The transfer integrates these few weights per
  // direction, not size() rows (compressor/transfer/direct_transfer.h).
  struct Lookup {
    std::array<std::uint32_t, 3> index{};  // into the material's light directions
    std::array<double, 3> weight{};
  };
  Lookup lookup(Vec3 light) const;
  std::size_t tabulated_count() const { return lights_; }
  // The basis at the material's light direction j (every cluster's row j of U_l): size() values.
  void tabulated(std::size_t j, float* out) const;

 private:
  // Light directions interpolated together: all of them, or those on one side of the
  // surface (mirrored above it).
  struct Side {
    explicit Side(const std::vector<Vec3>& directions) : lights(directions) {}
    DirectionInterpolator lights;
    std::vector<std::uint32_t> index;  // into the material's light directions
    std::vector<double> heights;       // |cos theta| of each
  };
  const ClusteredTucker& btf_;
  std::vector<Side> sides_;  // one (fading only when all above), or above and below
  bool fade_ = false;        // the cosine-ratio rule applies
  std::vector<std::size_t> offset_;
  std::size_t size_ = 0, lights_ = 0;
};

}  // namespace brt
