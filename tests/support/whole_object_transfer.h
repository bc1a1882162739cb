#pragma once
// Whole-object transfer orders in memory, for tests: what brt-compress transfer's stages
// compute vertex by vertex (direct_vertex, bounce_vertex) with checkpoints and lobe bases,
// here object by object without either, so a test can check an order against an
// independent estimate.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "compressor/transfer/bounce_transfer.h"
#include "compressor/transfer/direct_transfer.h"

namespace brt {

struct DirectTransfer {
  std::vector<Eigen::MatrixXf> vertices;  // per vertex: light basis rows x lobes
  double projection_error = 0;            // relative L2 of f against its projection (every 16th vertex)
  std::uint64_t rays = 0;
};

// Every vertex of an object. Deterministic at any thread count (vertices are independent).
DirectTransfer direct_transfer(const TransferScene& scene, std::size_t object, const SrbfProjector& projector);

// The direct transfer of every object as an order (the same matrix in each channel).
TransferOrder direct_order(const TransferScene& scene, const SrbfProjector& projector, double* projection_error,
                           std::uint64_t* rays);

// The next order, sampling `directions` lattice directions over the sphere (those above
// each vertex's tangent plane). Deterministic at any thread count.
TransferOrder bounce_order(const TransferScene& scene, const TransferOrder& previous, int directions,
                           std::uint64_t* rays);

}  // namespace brt
