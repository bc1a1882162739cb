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
// lobe basis instead of paying a lobes x lobes product per vertex). With the squared norms
// of its sampled function and of the projection's residual (measured on every 16th vertex,
// zero on the others), and the rays it traced.
struct DirectVertex {
  Eigen::MatrixXf inner;
  double norm2 = 0, residual2 = 0;
  std::uint64_t rays = 0;
};
DirectVertex direct_vertex(const TransferScene& scene, std::size_t object, std::size_t v,
                           const SrbfProjector& projector);

}  // namespace brt
