#pragma once
// Interreflection orders of the transfer (docs/design.md, "The transfer"): the light
// reaching p from direction w after one more bounce is what the first hit q that the
// occlusion rule accepts sends back towards p: q's BTF at (t_q, view towards p), i.e. its
// light weights, applied to q's transfer of the previous order interpolated over q's
// triangle. Orders are RGB (the BTF colours them). Surfaces reflect on the side their
// normal faces, and on both where the material is tabulated from below (bonn162 views); a
// material lit from below gathers light over the whole sphere.
#include <array>
#include <vector>

#include "compressor/transfer/direct_transfer.h"

namespace brt {

using RgbTransfer = std::array<Eigen::MatrixXf, 3>;  // per channel: light basis rows x lobes

struct TransferOrder {
  // [object][vertex], each channel lobes x light basis rows: transposed, so that a hit's
  // few rows are contiguous columns.
  std::vector<std::vector<RgbTransfer>> objects;
  bool grey = false;  // one matrix per vertex (in channel 0) for all three: the direct order
  // Orders reduced to per-object lobe bases W_o: change[q][p] = W_q^T Gram W_p (the Gram
  // metric's projection, W_o Gram-orthonormal) takes light arriving in q's lobe
  // coordinates to p's. Empty: every object in the SRBF lobes.
  std::vector<std::vector<Eigen::MatrixXf>> change;
};

// Vertex v of `object` in the next order, sampling the lattice directions `dirs` above its
// tangent plane (all of them for a material lit from below), into `out`: per channel a
// column-major matrix of light basis rows x the previous order's lobes, one after the
// other (a checkpoint record's layout, so a stage writes it in place). Counts its rays
// (and adds the multiply-adds of its products to `multiply_adds`, if given).
void bounce_vertex(const TransferScene& scene, const TransferOrder& previous, std::size_t object, std::size_t v,
                   const std::vector<Vec3>& dirs, float* out, std::uint64_t& rays,
                   std::uint64_t* multiply_adds = nullptr);

}  // namespace brt
