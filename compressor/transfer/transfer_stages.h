#pragma once
// The precompute stages of `brt-compress transfer` (docs/design.md, "Compression of the
// transfer"), each resumable from the checkpoint a chunk of vertices at a time:
//  1. sample: the raw direct integrals (light basis rows x all lobes, before the Gram
//     solve) of about 2048 vertices per object;
//  2. each object's lobe basis W_o: a Gram-orthonormal basis of the subspace keeping most
//     of the sample's L2 energy over the sphere (the leading eigenvectors of
//     L^T (sum_v D_v^T D_v) L, Gram = L L^T its Cholesky factor, mapped back by L^-T;
//     D_v = integrals Gram^-1); the energy W_o leaves out, scaled to every vertex, counts
//     in the error;
//  3. direct: every vertex's direct transfer in that basis, its Gram-metric projection's
//     coordinates D_v Gram W_o = integrals W_o, computed with the kernel folded into W_o
//     (direct_transfer.h), the sample's vertices by one lobes x rank product: the
//     raw transfer (tens of GB at 29k vertices) is never stored, only a tenth of it at 642
//     lobes and rank 64;
//  4. bounces in the bases: light and transfer are linear in the lobe coefficients, so
//     every order after the direct one is computed on the reduced transfer directly (9 R r
//     multiply-adds per hit instead of 9 R L; light from object q reaches p through
//     W_q^T Gram W_p). What this leaves out is the part of each order outside W_o, which
//     the compression's lobe rank would discard anyway.
// Memory holds at most one order (the one the next bounce reads); the sum of the orders is
// assembled per object from the checkpoint for the compression.
//
// On several processes (compressor/distributed/process_group.h) every stage's chunks are
// dealt out in turn, process p computing chunk k·P + p of each round, and process 0 appends
// them to its checkpoint in chunk order; the lobe bases and the order a bounce reads are
// process 0's, broadcast. A process other than 0 has no checkpoint: the sample vertices of its
// direct chunks it integrates again (the same records, bit for bit).
#include <Eigen/Core>
#include <atomic>
#include <cmath>

#include "compressor/distributed/process_group.h"
#include "compressor/transfer/bounce_transfer.h"
#include "compressor/transfer/transfer_checkpoint.h"
#include "compressor/transfer/vertex_clusters.h"

namespace brt {

// The work this process did in a stage (none for what it found in its checkpoint): its
// rays and the multiply-adds of its integrals and products, for brt_transfer_bench's
// floors (bench/transfer_bench.cpp).
struct StageWork {
  std::atomic<std::uint64_t> rays{0}, multiply_adds{0};
};
struct PrecomputeWork {
  StageWork sample, bases, direct, bounces, compression;
};

struct StageContext {
  const TransferScene& scene;
  const SrbfProjector& projector;
  TransferCheckpoint* checkpoint;  // process 0's; null on the others
  PrecomputeWork& work;
  std::size_t chunk = 1024;  // vertices per checkpoint
  ProcessGroup& processes = single_process();
};

struct ObjectLobeBasis {
  // W_o: lobes x min(rank, lobes), orthonormal in the Gram metric (W_o^T Gram W_o = I): a
  // vertex's coordinates D_v Gram W_o = integrals_v W_o
  Eigen::MatrixXf basis;
  double outside = 0;  // estimated sum over the vertices of the L2 energy over the sphere W_o leaves out
  double total = 0;    // the same estimate of the direct order's whole energy
};

// Stage 1: the sample's records the checkpoint lacks.
void run_sample_stage(const StageContext& c);

// Stage 2: per object its lobe basis, from its sample (on every process: process 0's):
// `rank` directions, or with its `relative_errors` entry > 0 the fewest (up to `rank`) that
// leave out at most that relative L2 error of the sample's direct transfer.
// `relative_errors` and `ranks`: per object (empty ranks: `rank` for every object).
std::vector<ObjectLobeBasis> lobe_bases(const StageContext& c, std::size_t rank,
                                        const std::vector<double>& relative_errors,
                                        const std::vector<std::size_t>& ranks = {});

void run_direct_stage(const StageContext& c, const std::vector<ObjectLobeBasis>& bases);

// The order a bounce reads: the reduced direct order (bounce 0) or bounce b (on every
// process: process 0's).
TransferOrder load_order(const StageContext& c, const std::vector<ObjectLobeBasis>& bases, int bounce);

// Order `bounce` (1, 2) from the previous one, both in the lobe bases.
void run_bounce_stage(const StageContext& c, const TransferOrder& previous, int bounce, int directions);

// Process 0 only: object o's transfer summed over orders first_order..bounces (0: the direct order), as features: row
// v = (channel, light basis row, reduced lobe) of vertex v, the lobe fastest. Also the
// rays of every stage and the direct projection's sums (over the vertices that measure it).
struct ObjectFeatures {
  FeatureMatrix features;
  std::uint64_t direct_rays = 0, bounce_rays = 0;
  double norm2 = 0, residual2 = 0;
  double projection_error() const { return norm2 > 0 ? std::sqrt(residual2 / norm2) : 0; }
};
ObjectFeatures object_features(const StageContext& c, std::size_t o, std::size_t rank, int first_order, int bounces);

}  // namespace brt
