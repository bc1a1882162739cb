#pragma once
// The precompute stages of `brt-compress transfer` (docs/design.md, "Compression of the
// transfer"), each resumable from the checkpoint a chunk of vertices at a time:
//  1. direct: every vertex's raw direct transfer D_v (light basis rows x all lobes) into
//     the checkpoint, the run's scratch file: it is never whole in memory;
//  2. each object's lobe basis W_o: the leading eigenvectors of sum_v D_v^T D_v over its
//     vertices (lobes x rank), streamed from the scratch file;
//  3. reduced: the direct transfer in those bases, D_v W_o (a tenth of the raw size at
//     642 lobes and rank 64), with the energy it leaves out;
//  4. bounces in the bases: light and transfer are linear in the lobe coefficients, so
//     every order after the direct one is computed on the reduced transfer directly (9 R r
//     multiply-adds per hit instead of 9 R L; light from object q reaches p through
//     W_q^T W_p). What this leaves out is the part of each order outside W_o, which the
//     compression's lobe rank would discard anyway.
// Memory holds at most one order (the one the next bounce reads); the sum of the orders is
// assembled per object from the checkpoint for the compression.
#include <Eigen/Core>

#include "compressor/transfer/bounce_transfer.h"
#include "compressor/transfer/transfer_checkpoint.h"
#include "compressor/transfer/vertex_clusters.h"

namespace brt {

struct StageContext {
  const TransferScene& scene;
  const SrbfProjector& projector;
  TransferCheckpoint& checkpoint;
  std::size_t chunk = 1024;  // vertices per checkpoint
};

void run_direct_stage(const StageContext& c);

struct DirectSummary {
  double projection_error = 0;  // relative, over every vertex of every object
  std::uint64_t rays = 0;
};
// Per object W_o: lobes x min(rank, lobes), orthonormal columns; and the direct stage's sums.
std::vector<Eigen::MatrixXf> lobe_bases(const StageContext& c, std::size_t rank, DirectSummary& summary);

void run_reduce_stage(const StageContext& c, const std::vector<Eigen::MatrixXf>& bases);

// The order a bounce reads: the reduced direct order (bounce 0) or bounce b.
TransferOrder load_order(const StageContext& c, const std::vector<Eigen::MatrixXf>& bases, int bounce);

// Order `bounce` (1, 2) from the previous one, both in the lobe bases.
void run_bounce_stage(const StageContext& c, const TransferOrder& previous, int bounce, int directions);

// Object o's transfer summed over the direct order and `bounces` bounces, as features: row
// v = (channel, light basis row, reduced lobe) of vertex v, the lobe fastest. Also the
// direct energy outside W_o (counted once per channel) and the bounces' rays.
struct ObjectFeatures {
  FeatureMatrix features;
  double outside_basis = 0;
  std::uint64_t bounce_rays = 0;
};
ObjectFeatures object_features(const StageContext& c, std::size_t o, std::size_t rank, int bounces);

}  // namespace brt
