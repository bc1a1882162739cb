#pragma once
// BRT run-time step 1 (docs/design.md, "Run-time"): per frame, every vertex's radiance
// coefficients r_p = T_p A l. T_p is the object's compressed transfer (rows: channel-major
// 3 x light basis, columns: the transfer's uniform SRBF lobes), A the product integrals
// between those lobes and the lighting's (a uniform, hybrid or free-lobe lighting asset
// alike, turned by the environment's rotation), l the lighting's RGB weights. Row (c, i)
// of r_p is the light arriving at p as seen through light basis function i in channel c;
// a hit is shaded by its texel's light weights for the view (MaterialEvaluator) dotted
// with r_p interpolated over its triangle.
//
// Relighting re-does only this product: per cluster the core contracted with the lit lobe
// vector (W^T A l, W the cluster's lobe factor), then per vertex its terms' coefficients.
#include <cstdint>
#include <vector>

#include "core/asset/transfer_asset.h"
#include "core/srbf/lobe_set.h"

namespace brt {

class VertexRadiance {
 public:
  // Throws brt::Error unless `object` is a transfer of the stored layout (3 x light basis
  // rows, the asset's uniform lobes, one slice per vertex).
  VertexRadiance(const TransferAsset& transfer, std::size_t object);

  // r_p of every vertex for `lighting` (already rotated to world space).
  void relight(const LobeSet& lighting);
  // r_p plus another transfer's r_p of the same mesh and light basis (sharp lights: the
  // indirect transfer's share of them, the bounce light per-hit tracing leaves out).
  // Throws brt::Error when the sizes differ.
  void add(const VertexRadiance& other);

  std::size_t rows() const { return rows_; }  // 3 x light basis size, channel-major
  std::size_t vertex_count() const { return vertices_; }
  // Vertex v's r_p: rows() floats.
  const float* at(std::size_t v) const { return radiance_.data() + v * rows_; }

 private:
  static std::vector<double> lit_lobes(const Factor& lobe, const std::vector<double>& lit);

  const TransferObjectAsset& object_;
  bool shared_lobe_factor_ = false;  // every cluster has the same lobe factor
  std::vector<Vec3> centres_;        // the transfer's uniform lobes
  double bandwidth_ = 0;
  std::size_t rows_ = 0, vertices_ = 0;
  std::vector<float> radiance_;
};

}  // namespace brt
