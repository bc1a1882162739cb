#pragma once
// The direct transfer of every vertex of one object (docs/design.md, "The transfer"): row
// (c, i) of T_p is the SRBF projection of f(w) = U^c_l(w in p's tile frame)_i * V_p(w),
// zero below p's tangent plane, V_p by the occlusion rule (TransferScene::escapes). The
// directions are the projector's world lattice, so kernels are computed once.
#include <Eigen/Core>
#include <vector>

#include "compressor/transfer/srbf_projection.h"
#include "compressor/transfer/transfer_scene.h"

namespace brt {

// One vertex's direct transfer before the Gram solve: inner(r, k) = integral of row r of
// f times G_k, so that the transfer is inner * Gram^-1 (the stages fold Gram^-1 into the
// lobe basis instead of paying a lobes x lobes product per vertex); or, given a lobe basis
// W, inner * W (rows x rank). With the squared norms of its sampled function and of the
// projection's residual (measured on every 16th vertex, or on about 256 per object where
// that is fewer; zero on the others), the rays it
// traced and the multiply-adds of its integrals.
struct DirectVertex {
  Eigen::MatrixXf inner;
  double norm2 = 0, residual2 = 0;
  std::uint64_t rays = 0, multiply_adds = 0;
};
// A bi_scale material's light basis is linear in its values at the material's light
// directions (LightBasis::lookup), so f = table E with up to 3 weights per direction in E,
// and f K = table (E K): 3 kernel rows per direction and one rows x lights x lobes product,
// not rows per direction (384 rows of the level-2 bunny against 81 lights). `light_basis`
// evaluates f itself, direction by direction, and integrates it (the check of the other).
enum class DirectPath { tabulated, light_basis };
DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector, DirectPath path = DirectPath::tabulated);

// A lobe basis W with the projector's kernel folded into it (SrbfProjector::fold).
struct FoldedBasis {
  FoldedBasis(const SrbfProjector& projector, const Eigen::MatrixXf& w) : basis(w), kernel(projector.fold(w)) {}
  const Eigen::MatrixXf& basis;
  SrbfProjector::RowMatrix kernel;
};
// The vertex's transfer in the basis, inner * W = table (E (K W)): a rank-wide row per
// lookup weight and one rows x lights x rank product (a Lambert object's f times the folded
// rows at its active directions; the vertices that measure the residual go through inner).
DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector, const FoldedBasis& basis);

}  // namespace brt
